"""Helpers shared by the report scripts (make_report.py, make_comparison.py).

Reading CSV files without a traceback on bad input, number parsing that turns
text into nan, and the trailing mean of the paper's average-velocity figure.
"""
import csv
import math
import sys


class ReportError(Exception):
    """Bad input: reported as one line, no traceback."""


def fail(prog, msg, code):
    print(f"{prog}: error: " + msg, file=sys.stderr)
    sys.exit(code)


def to_float(text):
    try:
        return float(text)
    except (TypeError, ValueError):
        return math.nan


def read_csv(path, required):
    """Returns (columns, rows as dicts). Raises ReportError on bad files."""
    try:
        with open(path, newline="", encoding="utf-8", errors="replace") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames is None:
                raise ReportError(f"{path} is empty (no header)")
            missing = [c for c in required if c not in reader.fieldnames]
            if missing:
                raise ReportError(f"{path}: missing column(s) {', '.join(missing)}")
            rows = [r for r in reader if any((v or "").strip() for v in r.values())]
            return list(reader.fieldnames), rows
    except OSError as e:
        raise ReportError(f"cannot read {path}: {e.strerror}")
    except csv.Error as e:
        raise ReportError(f"{path}: malformed CSV: {e}")


def column(rows, name):
    return [to_float(r.get(name)) for r in rows]


def finite_pairs(xs, ys):
    out = [(x, y) for x, y in zip(xs, ys) if math.isfinite(x) and math.isfinite(y)]
    return [p[0] for p in out], [p[1] for p in out]


def rolling_mean(ts, vs, window_s):
    """Trailing mean over window_s seconds (the paper's average-velocity view)."""
    out, j, acc = [], 0, 0.0
    for i in range(len(vs)):
        acc += vs[i]
        while ts[i] - ts[j] > window_s:
            acc -= vs[j]
            j += 1
        out.append(acc / (i - j + 1))
    return out


def import_pyplot(prog):
    """matplotlib.pyplot on the Agg backend, or exit 4 naming the package."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        fail(prog, f"matplotlib is not available to {sys.executable} (Debian: python3-matplotlib)", 4)
