#!/usr/bin/env python3
"""The paper's comparison as a campaign matrix (docs/study.md).

    study.py --config STUDY.yaml --out DIR [--bin-dir BIN] [--resume] [--only-check]

Flies every configuration of strategies x worlds x seeds x budgets with
mcq_scenario, computes each run's coverage against the simulator's truth over
time (mcq_ground coverage), compares each world and budget's runs
(mcq_ground compare), and writes into DIR:

    runs/<label>/             one complete run directory per flight
    truth/<world>.bt          the truth of each world (mcq_sim --export-truth)
    comparisons/<world>-<budget>s/   mcq_ground compare of that group's runs
    runs.csv                  one row per run: every metric, exit code, outcome, command
    results.csv               one row per configuration: mean and spread over seeds
    coverage_over_time.csv    per configuration: coverage mean/std/min/max over seeds on a time grid
    distance_over_time.csv    per configuration: distance from base, mean over seeds
    histograms.csv            per configuration: forward velocity and dv_fwd/dT histograms (share of samples)
    figures/*.png             coverage and distance over time, the histograms (matplotlib)
    results.md                ours against each baseline with ratios, where ours loses, the commands
    study.txt                 what was flown, skipped and failed

Exit codes (those of ./mcq): 0 every run flown and passed, the results written
and consistent; 1 a run failed or the results are inconsistent (each named on
stderr); 2 a bad study file or command line; 3 the harness could not run (a
missing program, a failed truth export).
"""
import argparse
import csv
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import time

import yaml

STRATEGIES = ("incremental_frontier", "nearest_frontier", "graph_based")
DEFAULT_STRATEGY = "incremental_frontier"  # what the flight stack flies without --strategy
LABEL_RE = re.compile(r"^[A-Za-z0-9._-]+$")
THRESHOLDS = (0.90, 0.95, 0.99)

# The metrics aggregated over seeds: (column, what it is, unit, higher is better?)
METRICS = [
    ("explored_final_m3", "explored volume at the end", "m^3", True),
    ("explored_at_600s_m3", "explored volume at 10 min", "m^3", True),
    ("explored_at_900s_m3", "explored volume at 15 min", "m^3", True),
    ("coverage_final", "coverage of the truth at the end", "fraction", True),
    ("time_to_90_s", "time to 90 % of the truth", "s", False),
    ("time_to_95_s", "time to 95 % of the truth", "s", False),
    ("time_to_99_s", "time to 99 % of the truth", "s", False),
    ("energy_used_J", "energy used", "J", False),
    ("energy_per_m3_J", "energy per explored m^3", "J/m^3", False),
    ("yaw_energy_frac", "share of energy used while yawing", "fraction", False),
    ("yaw_total_rad", "yaw turned", "rad", False),
    ("near_hover_frac", "near-hover share of exploring samples", "fraction", False),
    ("repositions", "re-positions", "count", None),
    ("max_distance_from_base_m", "farthest from base", "m", True),
    ("forward_mean_m_s", "forward velocity mean while exploring", "m/s", True),
    ("forward_std_m_s", "forward velocity spread while exploring", "m/s", False),
    ("fwd_accel_near_zero_frac", "share of exploring samples with abs(dv_fwd/dT) < 0.1 m/s^2", "fraction", True),
    ("duration_s", "mission time", "s", None),
]

FWD_BINS = [-0.5 + 0.1 * i for i in range(26)]          # -0.5 .. 2.0 m/s
ACC_BINS = [-1.0 + 0.05 * i for i in range(41)]         # -1.0 .. 1.0 m/s^2


class StudyError(Exception):
    pass


def fmt(v, digits=3):
    """A number for the Markdown tables."""
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "nan"
    if isinstance(v, int):
        return str(v)
    if abs(v) >= 100:
        return f"{v:,.0f}"
    if abs(v) >= 1:
        return f"{v:.2f}"
    return f"{v:.{digits}g}"


def csvnum(v):
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return "nan" if math.isnan(v) else f"{v:.10g}"


def number(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return float("nan")
    return v


# ---------------------------------------------------------------- study file

def _line(node):
    return node.start_mark.line + 1


def load_study(path, repo_root):
    """Reads and checks a study file: every error names the field and line."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise StudyError(f"{path}: cannot read: {e.strerror}")
    try:
        root = yaml.compose(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f":{mark.line + 1}" if mark else ""
        raise StudyError(f"{path}{where}: not YAML: {getattr(e, 'problem', e)}")
    errors = []

    def err(node, field, msg):
        errors.append(f"{path}:{_line(node) if node is not None else 0}: {field}: {msg}")

    if not isinstance(root, yaml.MappingNode):
        raise StudyError(f"{path}:1: the study must be a mapping")
    known = {"study", "description", "base_scenario", "ours", "strategies", "worlds", "seeds", "budgets_s",
             "map_snapshot_every_s", "truth_resolution_m", "return_allowance_s", "wall_time_limit_s", "vehicle"}
    nodes = {}
    for k, v in root.value:
        if k.value not in known:
            err(k, k.value, "unknown field (study, description, base_scenario, ours, strategies, worlds, seeds, "
                            "budgets_s, map_snapshot_every_s, truth_resolution_m, return_allowance_s, "
                            "wall_time_limit_s, vehicle)")
        elif k.value in nodes:
            err(k, k.value, "given twice")
        else:
            nodes[k.value] = v
    study_dir = os.path.dirname(os.path.abspath(path))

    def resolve(node, field, value):
        for base in (study_dir, repo_root):
            p = os.path.normpath(os.path.join(base, value))
            if os.path.isfile(p):
                return p
        err(node, field, f"no such file '{value}' (tried against {study_dir} and {repo_root})")
        return None

    def scalar(field, kind, required=False, default=None):
        node = nodes.get(field)
        if node is None:
            if required:
                errors.append(f"{path}:0: {field}: required")
            return default, None
        if not isinstance(node, yaml.ScalarNode):
            err(node, field, f"expected a {kind.__name__}")
            return default, node
        try:
            v = yaml.safe_load(node.value) if kind is not str else node.value
            if kind is float and isinstance(v, int) and not isinstance(v, bool):
                v = float(v)
            if not isinstance(v, kind) or isinstance(v, bool) and kind is not bool:
                raise ValueError
        except (ValueError, yaml.YAMLError):
            err(node, field, f"expected a {kind.__name__}, got '{node.value}'")
            return default, node
        return v, node

    def seq(field, required=True):
        node = nodes.get(field)
        if node is None:
            if required:
                errors.append(f"{path}:0: {field}: required")
            return []
        if not isinstance(node, yaml.SequenceNode) or not node.value:
            err(node, field, "expected a non-empty list")
            return []
        return node.value

    s = {"path": os.path.abspath(path)}
    s["name"], n = scalar("study", str, required=True, default="")
    if s["name"] and not LABEL_RE.match(s["name"]):
        err(n, "study", "letters, digits, '-', '_', '.' only")
    s["description"], _ = scalar("description", str, default="")
    base, n = scalar("base_scenario", str, required=True, default="")
    s["base_scenario"] = resolve(n, "base_scenario", base) if base else None
    veh, n = scalar("vehicle", str, default="")
    s["vehicle"] = resolve(n, "vehicle", veh) if veh else ""

    s["strategies"] = []
    for i, node in enumerate(seq("strategies")):
        v = node.value if isinstance(node, yaml.ScalarNode) else None
        if v not in STRATEGIES:
            err(node, f"strategies[{i}]", f"unknown strategy '{v}' ({', '.join(STRATEGIES)})")
        elif v in s["strategies"]:
            err(node, f"strategies[{i}]", f"'{v}' given twice")
        else:
            s["strategies"].append(v)
    s["ours"], n = scalar("ours", str, default=DEFAULT_STRATEGY)
    if s["ours"] not in s["strategies"] and s["strategies"]:
        err(n, "ours", f"'{s['ours']}' is not one of the study's strategies")

    s["worlds"] = []
    for i, node in enumerate(seq("worlds")):
        f = f"worlds[{i}]"
        if not isinstance(node, yaml.MappingNode):
            err(node, f, "expected a mapping with label and world")
            continue
        entry = {}
        for k, v in node.value:
            if k.value not in ("label", "world") or not isinstance(v, yaml.ScalarNode):
                err(k, f"{f}.{k.value}", "unknown field or not a scalar (label, world)")
                continue
            entry[k.value] = (v.value, v)
        if "label" not in entry or "world" not in entry:
            err(node, f, "needs label and world")
            continue
        label = entry["label"][0]
        if not LABEL_RE.match(label):
            err(entry["label"][1], f + ".label", "letters, digits, '-', '_', '.' only")
        if any(w["label"] == label for w in s["worlds"]):
            err(entry["label"][1], f + ".label", f"'{label}' given twice")
        wp = resolve(entry["world"][1], f + ".world", entry["world"][0])
        s["worlds"].append({"label": label, "world": wp})

    s["seeds"] = []
    for i, node in enumerate(seq("seeds")):
        try:
            v = int(node.value)
            if v < 0 or str(v) != node.value.strip():
                raise ValueError
        except (ValueError, AttributeError):
            err(node, f"seeds[{i}]", f"expected an integer >= 0, got '{getattr(node, 'value', '?')}'")
            continue
        if v in s["seeds"]:
            err(node, f"seeds[{i}]", f"seed {v} given twice")
        s["seeds"].append(v)

    s["budgets_s"] = []
    for i, node in enumerate(seq("budgets_s")):
        try:
            v = float(node.value)
            if not (0 < v <= 3600):
                raise ValueError
        except (ValueError, AttributeError):
            err(node, f"budgets_s[{i}]", f"expected a time budget in (0, 3600] s, got '{getattr(node, 'value', '?')}'")
            continue
        s["budgets_s"].append(v)

    for field, default, lo, hi in (("map_snapshot_every_s", 30.0, 1.0, 3600.0),
                                   ("truth_resolution_m", 0.2, 0.01, 10.0),
                                   ("return_allowance_s", 300.0, 0.0, 7200.0),
                                   ("wall_time_limit_s", 3600.0, 1.0, 86400.0)):
        v, n = scalar(field, float, default=default)
        if v is not None and not (lo <= v <= hi):
            err(n, field, f"must be in [{fmt(lo)}, {fmt(hi)}], got {v}")
        s[field] = v
    if errors:
        raise StudyError("\n".join(errors))
    return s


# ---------------------------------------------------------------- flying

def run_cmd(args, log_path, timeout=None):
    with open(log_path, "a", encoding="utf-8") as log:
        log.write("==> " + " ".join(shlex.quote(a) for a in args) + "\n")
        log.flush()
        try:
            return subprocess.run(args, stdout=log, stderr=subprocess.STDOUT, timeout=timeout).returncode
        except subprocess.TimeoutExpired:
            log.write("timed out\n")
            return 124
        except OSError as e:
            log.write(f"cannot start: {e}\n")
            return 127


def help_text(exe):
    try:
        return subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.TimeoutExpired):
        return ""


def summary_value(path, key):
    try:
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith(key + ": "):
                    return line[len(key) + 2:].strip()
    except OSError:
        pass
    return ""


def budget_plan_text(plan_text, budget_s):
    """The plan with time_budget_s set (the top-level key replaced or added)."""
    line = f"time_budget_s: {budget_s:g}"
    new, n = re.subn(r"(?m)^time_budget_s:[ \t]*[^\s#]*", line, plan_text)
    return new if n else plan_text.rstrip("\n") + "\n" + line + "\n"


def run_label(strategy, world, seed, budget_s):
    return f"{strategy}__{world}__s{seed}__{budget_s:g}s"


def configurations(s):
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            for st in s["strategies"]:
                for seed in s["seeds"]:
                    yield st, w, seed, b


def write_inputs(s, out):
    """A scenario per world and budget, from the base scenario."""
    inputs = os.path.join(out, "inputs")
    os.makedirs(inputs, exist_ok=True)
    with open(s["base_scenario"], encoding="utf-8") as f:
        base = yaml.safe_load(f) or {}
    base_dir = os.path.dirname(s["base_scenario"])
    plan_rel = base.get("plan")
    if not plan_rel:
        raise StudyError(f"{s['base_scenario']}: no plan")
    plan_path = None
    for root in (base_dir, REPO_ROOT):
        p = os.path.normpath(os.path.join(root, plan_rel))
        if os.path.isfile(p):
            plan_path = p
            break
    if plan_path is None:
        raise StudyError(f"{s['base_scenario']}: plan {plan_rel} not found")
    with open(plan_path, encoding="utf-8") as f:
        plan_text = f.read()
    scenarios = {}
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            key = (w["label"], b)
            plan_out = os.path.join(inputs, f"plan-{b:g}s.yaml")
            with open(plan_out, "w", encoding="utf-8") as f:
                f.write(f"# {plan_path} with time_budget_s {b:g} (study {s['name']})\n")
                f.write(budget_plan_text(plan_text, b))
            sc = {
                "name": f"{s['name']}-{w['label']}-{b:g}s",
                "world": w["world"],
                "plan": plan_out,
                "seed": int(base.get("seed", 1)),
                "lockstep": True,
                "sim_time_limit_s": b + s["return_allowance_s"],
                "wall_time_limit_s": s["wall_time_limit_s"],
                "map_snapshot_every_s": s["map_snapshot_every_s"],
                # Safety is checked on every run of the study: it lands and touches nothing.
                "expect": {"outcome": "landed", "max_collisions": 0},
            }
            if s["vehicle"]:
                sc["vehicle"] = s["vehicle"]
            elif base.get("vehicle"):
                sc["vehicle"] = os.path.normpath(os.path.join(base_dir, base["vehicle"]))
            if base.get("flight_config"):
                for root in (base_dir, REPO_ROOT):
                    p = os.path.normpath(os.path.join(root, base["flight_config"]))
                    if os.path.isfile(p):
                        sc["flight_config"] = p
                        break
            path = os.path.join(inputs, f"scenario-{w['label']}-{b:g}s.yaml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(f"# generated by the study {s['name']} from {s['base_scenario']}\n")
                yaml.safe_dump(sc, f, sort_keys=False)
            scenarios[key] = path
    return scenarios


def fly(s, out, bin_dir, resume, log):
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    os.makedirs(os.path.join(out, "truth"), exist_ok=True)
    os.makedirs(os.path.join(out, "logs"), exist_ok=True)
    scenario_exe = os.path.join(bin_dir, "mcq_scenario")
    sim_exe = os.path.join(bin_dir, "mcq_sim")
    ground_exe = os.path.join(bin_dir, "mcq_ground")
    for exe in (scenario_exe, sim_exe, ground_exe):
        if not os.access(exe, os.X_OK):
            raise StudyError(f"missing executable {exe} (build first: ./mcq build)")
    has_strategy = "--strategy" in help_text(scenario_exe)
    flown, skipped = [], []
    if has_strategy:
        flown = list(s["strategies"])
    else:
        # This build flies one strategy, the default; the others are skipped.
        flown = [st for st in s["strategies"] if st == DEFAULT_STRATEGY]
        skipped = [st for st in s["strategies"] if st != DEFAULT_STRATEGY]
    scenarios = write_inputs(s, out)
    truths = {}
    for w in s["worlds"]:
        t = os.path.join(out, "truth", w["label"] + ".bt")
        if not (resume and os.path.isfile(t)):
            cmd = [sim_exe, "--world", w["world"], "--export-truth", t, "--resolution", f"{s['truth_resolution_m']:g}"]
            log(f"truth of {w['label']}: {' '.join(cmd)}")
            if run_cmd(cmd, os.path.join(out, "logs", f"truth-{w['label']}.log"), timeout=1800) != 0:
                raise StudyError(f"truth export of {w['label']} failed (see {out}/logs/truth-{w['label']}.log)")
        truths[w["label"]] = (t, cmd_str([sim_exe, "--world", w["world"], "--export-truth", t, "--resolution",
                                           f"{s['truth_resolution_m']:g}"]))
    runs = []
    total = sum(1 for c in configurations(s) if c[0] in flown)
    k = 0
    for st, w, seed, b in configurations(s):
        label = run_label(st, w["label"], seed, b)
        run_dir = os.path.join(out, "runs", label)
        r = {"label": label, "strategy": st, "world": w["label"], "seed": seed, "budget_s": b, "run_dir": run_dir}
        if st not in flown:
            continue
        k += 1
        cmd = [scenario_exe, scenarios[(w["label"], b)], "--seed", str(seed), "--out", run_dir]
        if has_strategy:
            cmd += ["--strategy", st]
        r["command"] = cmd_str(cmd)
        if resume and os.path.isfile(os.path.join(run_dir, "summary.txt")):
            log(f"[{k}/{total}] {label}: kept (--resume)")
            # The scenario's exit code from its summary: 0 when its checks passed.
            r["exit_code"] = 0 if summary_value(os.path.join(run_dir, "summary.txt"), "verdict").startswith("PASS") \
                else 4
        else:
            log(f"[{k}/{total}] {label}")
            t0 = time.monotonic()
            r["exit_code"] = run_cmd(cmd, os.path.join(out, "logs", label + ".log"))
            log(f"    exit {r['exit_code']}, {time.monotonic() - t0:.0f} s wall, "
                f"outcome {summary_value(os.path.join(run_dir, 'summary.txt'), 'outcome') or '?'}")
        truth_bt, _ = truths[w["label"]]
        cov_cmd = [ground_exe, "coverage", run_dir, "--truth", truth_bt, "--out", run_dir]
        r["coverage_command"] = cmd_str(cov_cmd)
        r["coverage_exit"] = run_cmd(cov_cmd, os.path.join(out, "logs", label + ".log"), timeout=1800)
        runs.append(r)
    # One comparison per world and budget: the metrics of every run.
    comparisons = {}
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            # Only runs that left a record (a run that never flew would fail the whole comparison).
            group = [r for r in runs if r["world"] == w["label"] and r["budget_s"] == b
                     and (os.path.isfile(os.path.join(r["run_dir"], "flight", "flight_log.csv"))
                          or os.path.isfile(os.path.join(r["run_dir"], "telemetry.csv")))]
            if not group:
                continue
            cdir = os.path.join(out, "comparisons", f"{w['label']}-{b:g}s")
            cmd = [ground_exe, "compare"] + [f"{r['label']}={r['run_dir']}" for r in group] + \
                  ["--out", cdir, "--title", f"{s['name']}: {w['label']}, {b:g} s"]
            rc = run_cmd(cmd, os.path.join(out, "logs", f"compare-{w['label']}-{b:g}s.log"), timeout=1800)
            comparisons[(w["label"], b)] = (cdir, cmd_str(cmd), rc, [r["label"] for r in group])
    return {"runs": runs, "flown": flown, "skipped": skipped, "has_strategy": has_strategy,
            "truths": truths, "comparisons": comparisons}


def cmd_str(args):
    return " ".join(shlex.quote(a) for a in args)


# ---------------------------------------------------------------- results

def read_csv_dicts(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def run_metrics(s, flown):
    """Per run: the comparison's metrics, coverage, outcome and safety."""
    rows = []
    for (wl, b), (cdir, ccmd, rc, labels) in sorted(flown["comparisons"].items()):
        path = os.path.join(cdir, "comparison.csv")
        if not os.path.isfile(path):
            continue
        table = {r["label"]: r for r in read_csv_dicts(path)}
        for r in flown["runs"]:
            if r["world"] != wl or r["budget_s"] != b or r["label"] not in table:
                continue
            m = {k: number(v) for k, v in table[r["label"]].items() if k not in ("label", "source")}
            row = dict(r)
            row.update(m)
            row["compare_command"] = ccmd
            # mcq_ground compare writes series/runN.csv in the order of its arguments.
            row["series_csv"] = os.path.join(cdir, "series", f"run{labels.index(r['label']) + 1}.csv")
            cs = os.path.join(r["run_dir"], "coverage_summary.txt")
            row["coverage_final"] = number(summary_value(cs, "final_coverage_fraction"))
            row["coverage_source"] = summary_value(cs, "source") or "none"
            for th in THRESHOLDS:
                row[f"time_to_{int(th * 100)}_s"] = number(summary_value(cs, f"time_to_{int(th * 100)}_s"))
            row["truth_cells"] = number(summary_value(cs, "truth_cells"))
            summ = os.path.join(r["run_dir"], "summary.txt")
            row["outcome"] = summary_value(summ, "outcome") or "?"
            row["verdict"] = summary_value(summ, "verdict") or "?"
            row["summary_explored_m3"] = number(summary_value(os.path.join(r["run_dir"], "flight", "summary.txt"),
                                                              "explored_volume_m3"))
            row["collisions"] = last_collisions(os.path.join(r["run_dir"], "sim", "sim_truth.csv"))
            rows.append(row)
    return rows


def last_collisions(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            last = None
            for last in reader:
                pass
            return number(last["collisions"]) if last and "collisions" in last else float("nan")
    except OSError:
        return float("nan")


def runs_by_configuration(s, rows):
    """Each configuration (world, budget, strategy) in the study's order, with its runs over seeds (none: skipped)."""
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            for st in s["strategies"]:
                group = [r for r in rows if r["strategy"] == st and r["world"] == w["label"] and r["budget_s"] == b]
                if group:
                    yield w, b, st, group


def mean_std(values):
    v = [x for x in values if isinstance(x, (int, float)) and math.isfinite(x)]
    if not v:
        return float("nan"), float("nan"), 0, float("nan"), float("nan")
    m = sum(v) / len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1)) if len(v) > 1 else 0.0
    return m, sd, len(v), min(v), max(v)


def aggregate(s, rows):
    """One row per configuration (strategy, world, budget): mean, std, n over seeds."""
    out = []
    for w, b, st, group in runs_by_configuration(s, rows):
        a = {"strategy": st, "world": w["label"], "budget_s": b, "runs": len(group),
             "landed": sum(1 for r in group if r["outcome"] == "landed"),
             "with_contact": sum(1 for r in group if math.isfinite(r["collisions"]) and r["collisions"] > 0)}
        for col, _, _, _ in METRICS:
            m, sd, n, lo, hi = mean_std([r.get(col, float("nan")) for r in group])
            a[col + "_mean"], a[col + "_std"], a[col + "_n"] = m, sd, n
            a[col + "_min"], a[col + "_max"] = lo, hi
        out.append(a)
    return out


def time_series(path, tcol, vcol):
    try:
        rows = read_csv_dicts(path)
    except OSError:
        return [], []
    t = [number(r.get(tcol)) for r in rows]
    v = [number(r.get(vcol)) for r in rows]
    pairs = [(a, b) for a, b in zip(t, v) if math.isfinite(a) and math.isfinite(b)]
    return [p[0] for p in pairs], [p[1] for p in pairs]


def step_at(ts, vs, t):
    """The last value at or before t (coverage is known from a snapshot on); nan before the first."""
    last = float("nan")
    for a, b in zip(ts, vs):
        if a <= t:
            last = b
        else:
            break
    return last


def interp_at(ts, vs, t):
    if not ts or t < ts[0] or t > ts[-1]:
        return float("nan")
    for i in range(1, len(ts)):
        if ts[i] >= t:
            if ts[i] == ts[i - 1]:
                return vs[i]
            w = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            return vs[i - 1] + w * (vs[i] - vs[i - 1])
    return vs[-1]


def over_time(s, rows, step_s):
    """Coverage and distance from base on a common time grid, per configuration."""
    cov, dist = [], []
    for w, b, st, group in runs_by_configuration(s, rows):
        cseries = [time_series(os.path.join(r["run_dir"], "coverage.csv"), "t_s", "coverage_fraction")
                   for r in group]
        dseries = []
        for r in group:
            ts, vs = run_series(r, "distance_from_base_m")
            dseries.append((ts, vs))
        t_end = max([c[0][-1] for c in cseries if c[0]] + [d[0][-1] for d in dseries if d[0]] + [0.0])
        n = int(math.floor(t_end / step_s)) + 1
        for i in range(n + 1):
            t = min(i * step_s, t_end)
            m, sd, k, lo, hi = mean_std([step_at(ts, vs, t) for ts, vs in cseries])
            cov.append({"strategy": st, "world": w["label"], "budget_s": b, "t_s": t,
                        "coverage_mean": m, "coverage_std": sd, "coverage_min": lo, "coverage_max": hi,
                        "seeds": k})
            m, sd, k, lo, hi = mean_std([interp_at(ts, vs, t) for ts, vs in dseries])
            dist.append({"strategy": st, "world": w["label"], "budget_s": b, "t_s": t,
                         "distance_mean_m": m, "distance_std_m": sd, "seeds": k})
            if t >= t_end:
                break
    return cov, dist


def run_series(r, col):
    """A column of the run's comparison series (time from the mission start)."""
    return time_series(r["series_csv"], "t_s", col)


def histograms(s, rows):
    out = []
    for w, b, st, group in runs_by_configuration(s, rows):
        for name, col, bins in (("forward_velocity_m_s", "forward_speed_m_s", FWD_BINS),
                                ("fwd_accel_m_s2", "fwd_accel_m_s2", ACC_BINS)):
            values = []
            for r in group:
                ts, vs = run_series_exploring(r, col)
                values += vs
            counts = [0] * (len(bins) + 1)  # [below, bins..., above]
            for v in values:
                if v < bins[0]:
                    counts[0] += 1
                elif v >= bins[-1]:
                    counts[-1] += 1
                else:
                    counts[1 + min(len(bins) - 2, int((v - bins[0]) / (bins[1] - bins[0])))] += 1
            total = max(1, len(values))
            edges = [(-math.inf, bins[0])] + [(bins[i], bins[i + 1]) for i in range(len(bins) - 1)] + \
                    [(bins[-1], math.inf)]
            for (lo, hi), c in zip(edges, counts):
                out.append({"strategy": st, "world": w["label"], "budget_s": b, "quantity": name,
                            "lo": lo, "hi": hi, "samples": c, "share": c / total})
    return out


def run_series_exploring(r, col):
    try:
        rows = read_csv_dicts(r["series_csv"])
    except OSError:
        return [], []
    ts, vs = [], []
    for x in rows:
        v = number(x.get(col))
        if x.get("exploring") == "1" and math.isfinite(v):
            ts.append(number(x["t_s"]))
            vs.append(v)
    return ts, vs


def write_csv(path, rows, columns=None):
    if not rows:
        with open(path, "w", encoding="utf-8") as f:
            f.write(",".join(columns or []) + ("\n" if columns else ""))
        return
    cols = columns or list(rows[0].keys())
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow([csvnum(r.get(c)) if isinstance(r.get(c), float) else r.get(c, "") for c in cols])


RUN_COLUMNS = ["label", "strategy", "world", "seed", "budget_s", "exit_code", "outcome", "verdict", "collisions",
               "coverage_source", "truth_cells", "summary_explored_m3"] + [m[0] for m in METRICS] + \
              ["command", "coverage_command", "compare_command", "run_dir"]


def figures(s, cov, dist, hist, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        return f"figures not drawn: {e}"
    fdir = os.path.join(out, "figures")
    os.makedirs(fdir, exist_ok=True)
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            tag = f"{w['label']}-{b:g}s"
            for rows, ycol, sdcol, ylabel, fname in ((cov, "coverage_mean", "coverage_std", "coverage of the truth",
                                                      f"coverage_{tag}.png"),
                                                     (dist, "distance_mean_m", "distance_std_m",
                                                      "distance from base [m]", f"distance_{tag}.png")):
                fig, ax = plt.subplots(figsize=(7, 3.8))
                drawn = False
                for st in s["strategies"]:
                    g = [r for r in rows if r["strategy"] == st and r["world"] == w["label"] and r["budget_s"] == b
                         and math.isfinite(r[ycol])]
                    if not g:
                        continue
                    t = [r["t_s"] for r in g]
                    m = [r[ycol] for r in g]
                    sd = [r[sdcol] if math.isfinite(r[sdcol]) else 0.0 for r in g]
                    ax.plot(t, m, lw=1.4, label=st)
                    ax.fill_between(t, [a - d for a, d in zip(m, sd)], [a + d for a, d in zip(m, sd)], alpha=0.2)
                    drawn = True
                ax.axvline(b, color="0.6", ls=":", lw=0.8)
                ax.set_xlabel("mission time [s]")
                ax.set_ylabel(ylabel)
                ax.set_title(f"{w['label']}, {b:g} s budget: mean +- std over seeds")
                ax.grid(True, alpha=0.3)
                if drawn:
                    ax.legend(fontsize=8)
                fig.tight_layout()
                fig.savefig(os.path.join(fdir, fname), dpi=100)
                plt.close(fig)
            for q, xlabel in (("forward_velocity_m_s", "v_fwd [m/s]"), ("fwd_accel_m_s2", "dv_fwd / dT [m/s^2]")):
                fig, ax = plt.subplots(figsize=(7, 3.8))
                for st in s["strategies"]:
                    g = [r for r in hist if r["strategy"] == st and r["world"] == w["label"] and r["budget_s"] == b
                         and r["quantity"] == q and math.isfinite(r["lo"]) and math.isfinite(r["hi"])]
                    if g:
                        ax.step([r["lo"] for r in g] + [g[-1]["hi"]], [r["share"] for r in g] + [g[-1]["share"]],
                                where="post", lw=1.4, label=st)
                ax.set_xlabel(xlabel)
                ax.set_ylabel("share of exploring samples")
                ax.set_title(f"{w['label']}, {b:g} s: {q} while exploring (all seeds)")
                ax.grid(True, alpha=0.3)
                ax.legend(fontsize=8)
                fig.tight_layout()
                fig.savefig(os.path.join(fdir, f"hist_{q}_{tag}.png"), dpi=100)
                plt.close(fig)
    return ""


def results_markdown(s, flown, rows, agg, fig_note, argv):
    ours = s["ours"]
    L = [f"# Study {s['name']}: results", ""]
    if s["description"]:
        L += [s["description"], ""]
    L += [f"Produced by `{cmd_str(argv)}` from `{s['path']}`; every number below is a mean over seeds "
          f"(+- the sample standard deviation, n = seeds with a value) of the runs listed at the end, each with "
          f"its command. Metrics: docs/study.md.", ""]
    if flown["skipped"]:
        L += [f"**Skipped strategies:** {', '.join(flown['skipped'])}: this build's `mcq_scenario` has no "
              f"`--strategy` option, so only `{DEFAULT_STRATEGY}` (what the flight flies by default) was flown.", ""]
    failed = [r for r in flown["runs"] if r.get("exit_code") != 0]
    if failed:
        L += ["**Runs that did not pass** (exit code != 0: not landed, contact, or a failed step):", ""]
        for r in failed:
            L.append(f"- `{r['label']}`: exit {r.get('exit_code')}, "
                     f"outcome {summary_value(os.path.join(r['run_dir'], 'summary.txt'), 'outcome') or '?'}")
        L.append("")
    losses = []
    for w in s["worlds"]:
        for b in s["budgets_s"]:
            cfg = {a["strategy"]: a for a in agg if a["world"] == w["label"] and a["budget_s"] == b}
            if not cfg:
                continue
            L += [f"## {w['label']}, {b:g} s budget", ""]
            others = [st for st in s["strategies"] if st in cfg and st != ours]
            head = "| metric | " + " | ".join(st + (" (ours)" if st == ours else "") for st in s["strategies"]
                                               if st in cfg)
            head += "".join(f" | ours / {o}" for o in others) + " |"
            L += [head, "|" + "---|" * (1 + len([x for x in s["strategies"] if x in cfg]) + len(others))]
            L.append("| runs landed / with contact | " + " | ".join(
                f"{cfg[st]['landed']} of {cfg[st]['runs']} / {cfg[st]['with_contact']}" for st in s["strategies"]
                if st in cfg) + "".join(" | " for _ in others) + " |")
            for col, what, unit, higher in METRICS:
                cells = []
                for st in s["strategies"]:
                    if st not in cfg:
                        continue
                    a = cfg[st]
                    m, sd, n = a[col + "_mean"], a[col + "_std"], a[col + "_n"]
                    cells.append("n/a" if n == 0 else f"{fmt(m)} +- {fmt(sd)} (n={n})")
                ratios = []
                for o in others:
                    mo, mb = cfg.get(ours, {}).get(col + "_mean", float("nan")), cfg[o][col + "_mean"]
                    if ours in cfg and math.isfinite(mo) and math.isfinite(mb) and mb != 0:
                        ratios.append(f"{mo / mb:.2f}")
                        if higher is not None and ((mo < mb) if higher else (mo > mb)):
                            losses.append(f"{w['label']}, {b:g} s: {what}: ours {fmt(mo)} against {o} {fmt(mb)} "
                                          f"({'lower' if higher else 'higher'} is worse here; ratio {mo / mb:.2f})")
                    else:
                        ratios.append("n/a")
                L.append(f"| {what} [{unit}] | " + " | ".join(cells) + "".join(f" | {x}" for x in ratios) + " |")
            L.append("")
            L.append(f"Figures: `figures/coverage_{w['label']}-{b:g}s.png`, `figures/distance_{w['label']}-{b:g}s.png`, "
                     f"`figures/hist_forward_velocity_m_s_{w['label']}-{b:g}s.png`, "
                     f"`figures/hist_fwd_accel_m_s2_{w['label']}-{b:g}s.png`; the runs side by side: "
                     f"`comparisons/{w['label']}-{b:g}s/comparison.html`.")
            L.append("")
    L += ["## Where ours loses", ""]
    if not any(st != ours for st in flown["flown"]):
        L += ["No baseline was flown, so nothing here compares ours with a baseline yet.", ""]
    elif losses:
        L += [f"- {x}" for x in losses] + [""]
    else:
        L += ["On the means above, nowhere (check the spreads: a mean within one standard deviation is no win).", ""]
    L += ["The yaw energy share is the share of the energy used while the vehicle yaws faster than 0.1 rad/s: "
          "the records carry no per-rotor speeds or yaw torque, so the energy the yaw itself costs cannot be "
          "separated from the rest of the flight's.", ""]
    if fig_note:
        L += [f"Figures: {fig_note}", ""]
    L += ["## Commands", "", "Truth of each world:", ""]
    for wl, (_, cmd) in flown["truths"].items():
        L.append(f"- {wl}: `{cmd}`")
    L += ["", "Each run (flight, then its coverage):", ""]
    for r in flown["runs"]:
        L.append(f"- `{r['label']}`: `{r['command']}`; `{r['coverage_command']}`")
    L += ["", "Each world and budget's metrics (comparison.csv):", ""]
    for (wl, b), (_, cmd, _, _) in sorted(flown["comparisons"].items()):
        L.append(f"- {wl}, {b:g} s: `{cmd}`")
    L.append("")
    return "\n".join(L)


# ---------------------------------------------------------------- checks

def check_results(out):
    """Consistency of a results folder; returns a list of problems (empty: consistent)."""
    problems = []
    need = ["runs.csv", "results.csv", "coverage_over_time.csv", "distance_over_time.csv", "histograms.csv",
            "results.md", "study.txt"]
    for f in need:
        if not os.path.isfile(os.path.join(out, f)):
            problems.append(f"missing {f}")
    if problems:
        return problems
    runs = read_csv_dicts(os.path.join(out, "runs.csv"))
    if not runs:
        problems.append("runs.csv has no run")
    for r in runs:
        d = r["run_dir"]
        for f in ("summary.txt", "coverage.csv", "coverage_summary.txt", os.path.join("flight", "summary.txt")):
            if not os.path.isfile(os.path.join(d, f)):
                problems.append(f"{r['label']}: missing {f}")
        try:
            cov = read_csv_dicts(os.path.join(d, "coverage.csv"))
        except OSError:
            continue
        prev_t, prev_c = -math.inf, -math.inf
        for c in cov:
            t, f, k = number(c["t_s"]), number(c["coverage_fraction"]), number(c["known_truth_cells"])
            if not (0.0 <= f <= 1.0):
                problems.append(f"{r['label']}: coverage {f} at {t} s outside [0, 1]")
            if t < prev_t:
                problems.append(f"{r['label']}: coverage times not increasing at {t} s")
            if f < prev_c - 1e-12:
                problems.append(f"{r['label']}: coverage falls from {prev_c} to {f} at {t} s")
            tc = number(r["truth_cells"])
            if math.isfinite(tc) and abs(k / tc - f) > 1e-6:
                problems.append(f"{r['label']}: known {k} of {tc} cells is not the fraction {f}")
            prev_t, prev_c = t, f
        if cov and abs(number(cov[-1]["coverage_fraction"]) - number(r["coverage_final"])) > 1e-6:
            problems.append(f"{r['label']}: runs.csv coverage_final {r['coverage_final']} is not the last "
                            f"coverage.csv row {cov[-1]['coverage_fraction']}")
        vol, summ = number(r["explored_final_m3"]), number(r["summary_explored_m3"])
        if not (math.isfinite(vol) and math.isfinite(summ)) or abs(vol - summ) > max(1.0, 1e-3 * summ):
            problems.append(f"{r['label']}: explored volume {vol} m^3 in the results but {summ} m^3 in "
                            f"flight/summary.txt")
        for col in ("near_hover_frac", "fwd_accel_near_zero_frac", "yaw_energy_frac"):
            v = number(r[col])
            if math.isfinite(v) and not (0.0 <= v <= 1.0):
                problems.append(f"{r['label']}: {col} {v} outside [0, 1]")
    results = read_csv_dicts(os.path.join(out, "results.csv"))
    for a in results:
        group = [r for r in runs if r["strategy"] == a["strategy"] and r["world"] == a["world"]
                 and number(r["budget_s"]) == number(a["budget_s"])]
        if int(a["runs"]) != len(group):
            problems.append(f"{a['strategy']}/{a['world']}/{a['budget_s']}: {a['runs']} runs in results.csv, "
                            f"{len(group)} in runs.csv")
        for col in ("explored_final_m3", "coverage_final", "energy_per_m3_J"):
            m, _, _, _, _ = mean_std([number(r[col]) for r in group])
            ma = number(a[col + "_mean"])
            if math.isfinite(m) != math.isfinite(ma) or (math.isfinite(m) and abs(m - ma) > 1e-3 * max(1.0, abs(m))):
                problems.append(f"{a['strategy']}/{a['world']}/{a['budget_s']}: {col}_mean {ma} is not the mean "
                                f"of its runs {m}")
    cot = read_csv_dicts(os.path.join(out, "coverage_over_time.csv"))
    for a in results:
        g = [c for c in cot if c["strategy"] == a["strategy"] and c["world"] == a["world"]
             and number(c["budget_s"]) == number(a["budget_s"])]
        if not g:
            problems.append(f"{a['strategy']}/{a['world']}/{a['budget_s']}: no coverage over time")
        prev = -math.inf
        for c in g:
            m = number(c["coverage_mean"])
            if math.isfinite(m):
                if not (0.0 <= m <= 1.0):
                    problems.append(f"coverage_over_time: {m} outside [0, 1]")
                if m < prev - 1e-9 and number(c["seeds"]) >= 1 and int(c["seeds"]) == int(a["runs"]):
                    problems.append(f"{a['strategy']}/{a['world']}: mean coverage falls at {c['t_s']} s")
                prev = m
    hist = read_csv_dicts(os.path.join(out, "histograms.csv"))
    for a in results:
        for q in ("forward_velocity_m_s", "fwd_accel_m_s2"):
            share = sum(number(h["share"]) for h in hist if h["strategy"] == a["strategy"] and
                        h["world"] == a["world"] and number(h["budget_s"]) == number(a["budget_s"])
                        and h["quantity"] == q)
            if abs(share - 1.0) > 1e-6:
                problems.append(f"{a['strategy']}/{a['world']}/{a['budget_s']}: {q} histogram shares sum to {share}")
    return problems


# ---------------------------------------------------------------- main

REPO_ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def main(argv):
    ap = argparse.ArgumentParser(description="the paper's comparison as a campaign matrix (docs/study.md)")
    ap.add_argument("--config", required=True, help="study file (ground/studies/study.yaml)")
    ap.add_argument("--out", required=True, help="results folder")
    ap.add_argument("--bin-dir", default=os.path.join(REPO_ROOT, "build", "bin"), help="folder of the mcq_* programs")
    ap.add_argument("--resume", action="store_true", help="keep runs that already have a summary.txt in OUT")
    ap.add_argument("--fresh", action="store_true", help="remove OUT first (only a results folder of a study)")
    ap.add_argument("--only-check", action="store_true", help="check an existing results folder, fly nothing")
    ap.add_argument("--grid-s", type=float, default=None, help="time step of the over-time tables (default: the "
                                                                  "snapshot period)")
    a = ap.parse_args(argv[1:])
    out = os.path.abspath(a.out)
    if a.only_check:
        problems = check_results(out)
        for p in problems:
            print(f"study check: {p}", file=sys.stderr)
        print(f"study check: {out}: {'consistent' if not problems else str(len(problems)) + ' problem(s)'}")
        return 0 if not problems else 1
    try:
        s = load_study(a.config, REPO_ROOT)
    except StudyError as e:
        print(f"study: {e}", file=sys.stderr)
        return 2
    if a.fresh and os.path.isdir(out):
        if os.listdir(out) and not (os.path.isdir(os.path.join(out, "inputs")) or
                                    os.path.isfile(os.path.join(out, "study.txt"))):
            print(f"study: --fresh: {out} is not a study's results folder; not removed", file=sys.stderr)
            return 2
        shutil.rmtree(out)
    os.makedirs(out, exist_ok=True)

    def log(msg):
        print(f"[study] {msg}", flush=True)

    t0 = time.monotonic()
    try:
        flown = fly(s, out, os.path.abspath(a.bin_dir), a.resume, log)
    except StudyError as e:
        print(f"study: {e}", file=sys.stderr)
        return 3
    rows = run_metrics(s, flown)
    agg = aggregate(s, rows)
    cov, dist = over_time(s, rows, a.grid_s or s["map_snapshot_every_s"])
    hist = histograms(s, rows)
    write_csv(os.path.join(out, "runs.csv"), rows, RUN_COLUMNS)
    agg_cols = ["strategy", "world", "budget_s", "runs", "landed", "with_contact"] + \
               [m[0] + sfx for m in METRICS for sfx in ("_mean", "_std", "_n", "_min", "_max")]
    write_csv(os.path.join(out, "results.csv"), agg, agg_cols)
    write_csv(os.path.join(out, "coverage_over_time.csv"), cov,
              ["strategy", "world", "budget_s", "t_s", "coverage_mean", "coverage_std", "coverage_min",
               "coverage_max", "seeds"])
    write_csv(os.path.join(out, "distance_over_time.csv"), dist,
              ["strategy", "world", "budget_s", "t_s", "distance_mean_m", "distance_std_m", "seeds"])
    write_csv(os.path.join(out, "histograms.csv"), hist,
              ["strategy", "world", "budget_s", "quantity", "lo", "hi", "samples", "share"])
    fig_note = figures(s, cov, dist, hist, out)
    with open(os.path.join(out, "results.md"), "w", encoding="utf-8") as f:
        f.write(results_markdown(s, flown, rows, agg, fig_note, ["./mcq", "study"] + argv[1:]))
    failed = [r for r in flown["runs"] if r.get("exit_code") != 0 or r.get("coverage_exit") != 0]
    with open(os.path.join(out, "study.txt"), "w", encoding="utf-8") as f:
        f.write(f"study: {s['name']}\nstudy_file: {s['path']}\n")
        f.write(f"strategies_flown: {' '.join(flown['flown'])}\n")
        f.write(f"strategies_skipped: {' '.join(flown['skipped']) or '(none)'}\n")
        f.write(f"runs: {len(flown['runs'])}\nruns_failed: {len(failed)}\n")
        f.write(f"wall_time_s: {time.monotonic() - t0:.0f}\n")
        for r in flown["runs"]:
            f.write(f"run {r['label']}: exit {r.get('exit_code')}, coverage exit {r.get('coverage_exit')}\n")
    for r in failed:
        summ = os.path.join(r["run_dir"], "summary.txt")
        print(f"study: run {r['label']} failed: exit {r.get('exit_code')}, coverage exit {r.get('coverage_exit')}, "
              f"outcome {summary_value(summ, 'outcome') or '?'}, verdict {summary_value(summ, 'verdict') or '?'} "
              f"(logs: {out}/logs/{r['label']}.log, {r['run_dir']}/logs/)", file=sys.stderr)
    problems = check_results(out)
    for p in problems:
        print(f"study check: {p}", file=sys.stderr)
    log(f"{len(flown['runs'])} runs ({len(failed)} failed), skipped strategies: "
        f"{', '.join(flown['skipped']) or 'none'}; {out}/results.md")
    if flown["skipped"]:
        log(f"skipped: {', '.join(flown['skipped'])} (this mcq_scenario has no --strategy)")
    return 0 if not failed and not problems else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
