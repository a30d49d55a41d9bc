#!/usr/bin/env python3
"""Mission report of an MCQ run directory.

Reads telemetry.csv (required), events.csv, map_points.csv or map.xyz
(optional) and writes report.html with PNG figures next to it: explored
volume, distance from base, forward velocity, histograms of forward-velocity
and acceleration samples (the paper's exploration metrics), energy, and a top
view of the trajectory over the occupied voxels of the map.

Usage: make_report.py RUN_DIR [--out report.html] [--title TEXT]
Exit codes: 0 ok, 2 bad input, 3 unexpected failure, 4 matplotlib missing.
Errors are one line on stderr starting with "make_report: error:".
"""
import argparse
import html
import math
import os
import sys

from report_common import (ReportError, column, finite_pairs, import_pyplot, read_csv,
                           rolling_mean, to_float)
from report_common import fail as _fail
from view3d import html_section


def fail(msg, code):
    _fail("make_report", msg, code)


def read_map_points(run_dir):
    """Occupied voxel centres (x, y) for the top view, or None."""
    pts_csv = os.path.join(run_dir, "map_points.csv")
    pts_xyz = os.path.join(run_dir, "map.xyz")
    xs, ys = [], []
    if os.path.isfile(pts_csv):
        cols, rows = read_csv(pts_csv, [])
        xn = "x_m" if "x_m" in cols else "x"
        yn = "y_m" if "y_m" in cols else "y"
        if xn not in cols or yn not in cols:
            raise ReportError(f"{pts_csv}: needs columns x_m,y_m (or x,y)")
        xs, ys = finite_pairs(column(rows, xn), column(rows, yn))
    elif os.path.isfile(pts_xyz):
        with open(pts_xyz, encoding="utf-8", errors="replace") as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 2:
                    x, y = to_float(parts[0]), to_float(parts[1])
                    if math.isfinite(x) and math.isfinite(y):
                        xs.append(x)
                        ys.append(y)
    else:
        return None
    # A long tube maps to millions of voxels; 200k dots draw the same picture fast.
    step = max(1, len(xs) // 200000)
    return xs[::step], ys[::step]


def summary(cols, rows, events):
    t = column(rows, "t_s")
    s = []

    def last(name):
        v = [x for x in column(rows, name) if math.isfinite(x)] if name in cols else []
        return v[-1] if v else None

    def vmax(name):
        v = [x for x in column(rows, name) if math.isfinite(x)] if name in cols else []
        return max(v) if v else None

    ft = [x for x in t if math.isfinite(x)]
    s.append(("Recorded time", f"{ft[-1] - ft[0]:.1f} s" if ft else "n/a"))
    s.append(("Telemetry samples", str(len(rows))))
    if "phase" in cols and rows:
        s.append(("Final phase", rows[-1].get("phase", "")))
        for tm, ph in phase_starts(cols, rows):
            s.append((f"{ph.capitalize()} began at", f"t = {tm:.1f} s"))
    for name, label, fmt in [
        ("mission_time_s", "Mission time", "{:.1f} s"),
        ("explored_volume_m3", "Explored volume (final)", "{:.0f} m^3"),
        ("energy_used_J", "Energy used", "{:.0f} J"),
        ("battery_soc", "Battery (final)", None),
        ("repositions", "Global re-positions", "{:.0f}"),
        ("rejected_samples", "Rejected DDS samples", "{:.0f}"),
    ]:
        v = last(name)
        if v is not None:
            s.append((label, f"{100 * v:.1f} %" if fmt is None else fmt.format(v)))
    v = vmax("distance_from_base_m")
    if v is not None:
        s.append(("Max distance from base", f"{v:.1f} m"))
    if all(c in cols for c in ("x_m", "y_m", "z_m")):
        x, y, z = column(rows, "x_m"), column(rows, "y_m"), column(rows, "z_m")
        length = 0.0
        for i in range(1, len(rows)):
            d = math.dist((x[i - 1], y[i - 1], z[i - 1]), (x[i], y[i], z[i]))
            if math.isfinite(d):
                length += d
        s.append(("Path length", f"{length:.1f} m"))
    if "forward_speed_m_s" in cols:
        fv = [v for v in column(rows, "forward_speed_m_s") if math.isfinite(v)]
        if fv:
            s.append(("Mean forward speed", f"{sum(fv) / len(fv):.2f} m/s"))
            s.append(("Max forward speed", f"{max(fv):.2f} m/s"))
            near = sum(1 for v in fv if abs(v) < 0.1) / len(fv)
            s.append(("Samples near hover (|v_fwd| < 0.1 m/s)", f"{100 * near:.1f} %"))
    if events is not None:
        counts = {}
        for e in events:
            counts[e.get("severity", "")] = counts.get(e.get("severity", ""), 0) + 1
        s.append(("Events", ", ".join(f"{k or '?'}: {v}" for k, v in sorted(counts.items())) or "0"))
    return s


def phase_starts(cols, rows):
    """[(t_s, phase)] where the phase changes to homing or landing (figure markers)."""
    if "phase" not in cols:
        return []
    out, prev = [], None
    for r in rows:
        ph = (r.get("phase") or "").strip()
        t = to_float(r.get("t_s"))
        if ph != prev and ph in ("homing", "landing", "failsafe", "aborted") and math.isfinite(t):
            out.append((t, ph))
        prev = ph
    return out


def make_figures(plt, cols, rows, map_xy, out_dir):
    """Returns a list of (title, file name or None, note)."""
    t = column(rows, "t_s")
    figs = []
    markers = phase_starts(cols, rows)

    def mark_phases(ax):
        for tm, ph in markers:
            ax.axvline(tm, color="0.4", ls="--", lw=0.8)
            ax.annotate(ph, (tm, 1.0), xycoords=("data", "axes fraction"), fontsize=7,
                        rotation=90, va="top", ha="right", color="0.3")

    def missing(title, *names):
        absent = [n for n in names if n not in cols]
        if absent:
            figs.append((title, None, "not recorded (column " + ", ".join(absent) + ")"))
            return True
        return False

    def line(fname, title, name, ylabel, scale=1.0, mean_window_s=None):
        if missing(title, name):
            return
        xs, ys = finite_pairs(t, [v * scale for v in column(rows, name)])
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(xs, ys, lw=1.0 if mean_window_s else 1.2, label=name)
        if mean_window_s and xs:
            ax.plot(xs, rolling_mean(xs, ys, mean_window_s), lw=1.6, color="tab:orange",
                    label=f"{mean_window_s:.0f} s mean")
            ax.legend(loc="best", fontsize=8)
        mark_phases(ax)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=100)
        plt.close(fig)
        figs.append((title, fname, ""))

    def hist(fname, title, name, xlabel):
        if missing(title, name):
            return
        vs = [v for v in column(rows, name) if math.isfinite(v)]
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.hist(vs, bins=40)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("samples")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=100)
        plt.close(fig)
        figs.append((title, fname, ""))

    line("explored_volume.png", "Explored volume", "explored_volume_m3", "volume [m^3]")
    line("distance_from_base.png", "Distance from base", "distance_from_base_m", "distance [m]")
    line("forward_velocity.png", "Forward velocity", "forward_speed_m_s", "v_fwd [m/s]",
         mean_window_s=10.0)
    hist("forward_velocity_hist.png", "Forward-velocity samples", "forward_speed_m_s",
         "v_fwd [m/s]")
    # The paper's acceleration samples: the signed change of forward velocity
    # between samples over the time between them (dv_fwd / dT), not |a|.
    title = "Acceleration samples (dv_fwd / dT)"
    if not missing(title, "forward_speed_m_s"):
        t, v = column(rows, "t_s"), column(rows, "forward_speed_m_s")
        acc = [(v[i] - v[i - 1]) / (t[i] - t[i - 1]) for i in range(1, len(t))
               if t[i] > t[i - 1] and math.isfinite(v[i]) and math.isfinite(v[i - 1])]
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.hist(acc, bins=40)
        ax.set_xlabel("dv_fwd / dT [m/s^2]")
        ax.set_ylabel("samples")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "acceleration_hist.png"), dpi=100)
        plt.close(fig)
        figs.append((title, "acceleration_hist.png", ""))

    title = "Energy"
    if not missing(title, "energy_used_J"):
        xs, ys = finite_pairs(t, [v / 1000.0 for v in column(rows, "energy_used_J")])
        fig, ax = plt.subplots(figsize=(7, 3.5))
        ax.plot(xs, ys, lw=1.2, label="energy used")
        ax.set_xlabel("time [s]")
        ax.set_ylabel("energy used [kJ]")
        ax.grid(True, alpha=0.3)
        if "battery_soc" in cols:
            bx, by = finite_pairs(t, [100 * v for v in column(rows, "battery_soc")])
            ax2 = ax.twinx()
            ax2.plot(bx, by, lw=1.0, color="tab:red", label="battery")
            ax2.set_ylabel("battery [%]", color="tab:red")
        mark_phases(ax)
        ax.set_title(title)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "energy.png"), dpi=100)
        plt.close(fig)
        figs.append((title, "energy.png", ""))

    title = "Trajectory (top view)"
    if not missing(title, "x_m", "y_m"):
        xs, ys = finite_pairs(column(rows, "x_m"), column(rows, "y_m"))
        fig, ax = plt.subplots(figsize=(7, 6))
        note = ""
        if map_xy is not None and map_xy[0]:
            ax.scatter(map_xy[0], map_xy[1], s=0.5, c="0.6", marker=".", label="occupied voxels")
        else:
            note = "no map_points.csv / map.xyz in the run directory: trajectory only"
        ax.plot(xs, ys, lw=1.2, color="tab:blue", label="trajectory")
        if xs:
            ax.plot(xs[0], ys[0], "go", label="start")
            ax.plot(xs[-1], ys[-1], "rs", label="end")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
        ax.set_title(title)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, "trajectory_top.png"), dpi=100)
        plt.close(fig)
        figs.append((title, "trajectory_top.png", note))
    return figs


def write_html(path, title, summ, figs, events, view3d=None, view3d_note=None):
    e = html.escape
    parts = [
        "<!DOCTYPE html>",
        f"<html><head><meta charset='utf-8'><title>{e(title)}</title>",
        "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
        "td,th{border:1px solid #ccc;padding:2px 8px;text-align:left}"
        "img{max-width:100%}</style></head><body>",
        f"<h1>{e(title)}</h1>",
        "<h2>Summary</h2><table id='summary'>",
    ]
    parts += [f"<tr><th>{e(k)}</th><td>{e(v)}</td></tr>" for k, v in summ]
    parts.append("</table>")
    if view3d:
        parts.append(view3d)
    elif view3d_note:
        parts.append(f"<h2>3-D view</h2><p><em>Not drawn: {e(view3d_note)}</em></p>")
    for ftitle, fname, note in figs:
        parts.append(f"<h2>{e(ftitle)}</h2>")
        if fname:
            parts.append(f"<img src='{e(fname)}' alt='{e(ftitle)}'>")
        if note:
            parts.append(f"<p><em>{e(note)}</em></p>")
    if events is not None:
        parts.append(f"<h2>Events ({len(events)})</h2><table id='events'>")
        parts.append("<tr><th>t [s]</th><th>source</th><th>severity</th><th>code</th>"
                     "<th>text</th></tr>")
        for ev in events[:500]:
            parts.append("<tr>" + "".join(
                f"<td>{e(ev.get(k, '') or '')}</td>"
                for k in ("t_s", "source", "severity", "code", "text")) + "</tr>")
        parts.append("</table>")
        if len(events) > 500:
            parts.append(f"<p>{len(events) - 500} more events in events.csv</p>")
    parts.append("</body></html>")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")


def main():
    ap = argparse.ArgumentParser(description="MCQ mission report")
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="HTML path (default RUN_DIR/report.html)")
    ap.add_argument("--title", default=None)
    ap.add_argument("--web-dir", default=os.environ.get("MCQ_WEB_DIR", ""),
                    help="node_modules holding three.js for the 3-D view (ground/report/web)")
    a = ap.parse_args()

    run_dir = a.run_dir
    if not os.path.isdir(run_dir):
        raise ReportError(f"run directory {run_dir} does not exist")
    tel = os.path.join(run_dir, "telemetry.csv")
    if not os.path.isfile(tel):
        raise ReportError(f"no telemetry.csv in {run_dir}")
    cols, rows = read_csv(tel, ["t_s"])
    if not rows:
        raise ReportError(f"{tel} has a header but no rows")
    if not any(math.isfinite(v) for v in column(rows, "t_s")):
        raise ReportError(f"{tel}: column t_s holds no numbers")
    ev_path = os.path.join(run_dir, "events.csv")
    events = read_csv(ev_path, ["t_s"])[1] if os.path.isfile(ev_path) else None
    map_xy = read_map_points(run_dir)

    plt = import_pyplot("make_report")

    out = a.out or os.path.join(run_dir, "report.html")
    out_dir = os.path.dirname(os.path.abspath(out))
    figs = make_figures(plt, cols, rows, map_xy, out_dir)
    title = a.title or f"MCQ mission report: {os.path.basename(os.path.abspath(run_dir))}"
    view3d, view3d_note = html_section(a.web_dir, cols, rows, events, run_dir)
    if view3d_note:
        print(f"make_report: no 3-D view: {view3d_note}", file=sys.stderr)
    write_html(out, title, summary(cols, rows, events), figs, events, view3d, view3d_note)
    print(out)


if __name__ == "__main__":
    try:
        main()
    except ReportError as err:
        fail(str(err), 2)
    except Exception as err:  # never dump a traceback on the operator
        fail(f"unexpected {type(err).__name__}: {err}", 3)
