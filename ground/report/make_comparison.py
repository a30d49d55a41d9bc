#!/usr/bin/env python3
"""Comparison of MCQ runs (planners, settings, seeds) as in the paper's
simulation section: explored volume, distance from base and forward velocity
over mission time, and histograms of the forward-velocity and acceleration
samples taken while exploring, overlaid for every run; the metrics table
computed by the ground library (comparison.csv) on top.

The series files are written by mcq_ground compare (ground/report/comparison.cpp):
t_s from the mission start, exploring 0/1, derived columns filled in.

Usage: make_comparison.py --out comparison.html --metrics comparison.csv
                          --run LABEL SERIES.csv [--run LABEL SERIES.csv ...]
Exit codes: 0 ok, 2 bad input, 3 unexpected failure, 4 matplotlib missing.
"""
import argparse
import html
import math
import os
import sys

from report_common import ReportError, column, finite_pairs, import_pyplot, read_csv, rolling_mean
from report_common import fail as _fail

SERIES_COLUMNS = ["t_s", "exploring", "x_m", "y_m", "forward_speed_m_s", "accel_m_s2",
                  "explored_volume_m3", "distance_from_base_m", "energy_used_J", "fwd_accel_m_s2"]


def fail(msg, code):
    _fail("make_comparison", msg, code)


def load_runs(specs):
    runs = []
    for label, path in specs:
        _, rows = read_csv(path, SERIES_COLUMNS)
        if not rows:
            raise ReportError(f"{path}: no samples")
        runs.append({"label": label, "rows": rows})
    return runs


def make_figures(plt, runs, out_dir):
    figs = []

    def over_time(fname, title, name, ylabel, scale=1.0, mean_window_s=None):
        fig, ax = plt.subplots(figsize=(7, 3.8))
        drawn = False
        for r in runs:
            t = column(r["rows"], "t_s")
            xs, ys = finite_pairs(t, [v * scale for v in column(r["rows"], name)])
            if not xs:
                continue
            if mean_window_s:
                ys = rolling_mean(xs, ys, mean_window_s)
            ax.plot(xs, ys, lw=1.3, label=r["label"])
            drawn = True
        for mark in (600.0, 900.0):  # the paper's 10 and 15 minute budgets
            ax.axvline(mark, color="0.6", ls=":", lw=0.8)
        ax.set_xlabel("mission time [s]")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        if drawn:
            ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=100)
        plt.close(fig)
        figs.append((title, fname if drawn else None, "" if drawn else "no run records " + name))

    def histogram(fname, title, name, xlabel):
        fig, ax = plt.subplots(figsize=(7, 3.8))
        values = []
        for r in runs:
            vs = [v for v, e in zip(column(r["rows"], name), column(r["rows"], "exploring"))
                  if math.isfinite(v) and e == 1.0]
            values.append((r["label"], vs))
        finite = [v for _, vs in values for v in vs]
        if finite:
            lo, hi = min(finite), max(finite)
            bins = [lo + (hi - lo) * i / 40 for i in range(41)] if hi > lo else 10
            for label, vs in values:
                if vs:
                    # Share of each run's samples: runs of different length compare.
                    ax.hist(vs, bins=bins, histtype="step", lw=1.4, label=label,
                            weights=[1.0 / len(vs)] * len(vs))
            ax.legend(loc="best", fontsize=8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel("share of exploring samples")
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, fname), dpi=100)
        plt.close(fig)
        figs.append((title, fname if finite else None, "" if finite else "no samples while exploring"))

    over_time("cmp_explored_volume.png", "Explored volume", "explored_volume_m3", "volume [m^3]")
    over_time("cmp_distance_from_base.png", "Distance from base", "distance_from_base_m", "distance [m]")
    over_time("cmp_forward_velocity.png", "Forward velocity (10 s mean)", "forward_speed_m_s",
              "v_fwd [m/s]", mean_window_s=10.0)
    over_time("cmp_energy.png", "Energy used", "energy_used_J", "energy [kJ]", scale=1e-3)
    histogram("cmp_forward_velocity_hist.png", "Forward-velocity samples while exploring",
              "forward_speed_m_s", "v_fwd [m/s]")
    # The paper's acceleration samples: the signed change of forward velocity
    # between samples over the time between them (not the 3-D magnitude).
    histogram("cmp_acceleration_hist.png", "Acceleration samples while exploring (dv_fwd / dT)",
              "fwd_accel_m_s2", "dv_fwd / dT [m/s^2]")

    fig, ax = plt.subplots(figsize=(7, 6))
    for r in runs:
        xs, ys = finite_pairs(column(r["rows"], "x_m"), column(r["rows"], "y_m"))
        ax.plot(xs, ys, lw=1.1, label=r["label"])
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title("Trajectories (top view)")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "cmp_trajectories.png"), dpi=100)
    plt.close(fig)
    figs.append(("Trajectories (top view)", "cmp_trajectories.png", ""))
    return figs


# The headline figures of the per-configuration table (configurations.csv has every one).
CONFIG_SHOWN = ["explored_final_m3", "explored_at_600s_m3", "explored_at_900s_m3", "forward_mean_m_s",
                "near_hover_frac", "max_distance_from_base_m", "energy_per_m3_J", "yaw_energy_frac", "repositions"]


def config_table(conf_rows):
    """HTML of mean +- sample standard deviation over each configuration's runs."""
    e = html.escape
    parts = ["<h2>Per configuration</h2><p>Mean &plusmn; sample standard deviation over the runs of each "
             "configuration (runs that differ only in their seed); configurations.csv has every figure "
             "with n, min and max.</p><table id='configurations'><tr><th>configuration</th><th>runs</th>"]
    parts += [f"<th>{e(c)}</th>" for c in CONFIG_SHOWN]
    parts.append("</tr>")
    for row in conf_rows:
        cells = [f"<td>{e(row.get('configuration', ''))}</td>", f"<td>{e(row.get('runs', ''))}</td>"]
        for c in CONFIG_SHOWN:
            m, sd = row.get(c + "_mean", "nan"), row.get(c + "_std", "nan")
            try:
                text = "n/a" if m in ("", "nan") else f"{float(m):.4g} &plusmn; {float(sd):.3g}"
            except ValueError:
                text = "n/a"
            cells.append(f"<td>{text}</td>")
        parts.append("<tr>" + "".join(cells) + "</tr>")
    parts.append("</table>")
    return parts


def write_html(path, title, metric_cols, metric_rows, figs, conf_rows=None):
    e = html.escape
    parts = ["<!DOCTYPE html>",
             f"<html><head><meta charset='utf-8'><title>{e(title)}</title>",
             "<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
             "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right;font-size:90%}"
             "img{max-width:100%}</style></head><body>",
             f"<h1>{e(title)}</h1>", "<h2>Metrics</h2><table id='metrics'><tr>"]
    shown = [c for c in metric_cols if c != "source"]
    parts += [f"<th>{e(c)}</th>" for c in shown]
    parts.append("</tr>")
    for row in metric_rows:
        parts.append("<tr>" + "".join(f"<td>{e(row.get(c, '') or '')}</td>" for c in shown) + "</tr>")
    parts.append("</table><p>Forward-velocity and acceleration statistics are over the samples "
                 "taken while exploring; near_hover_frac is the share with |v_fwd| &lt; 0.1 m/s. "
                 "Dotted lines mark 10 and 15 minutes.</p>")
    if conf_rows:
        parts += config_table(conf_rows)
    for ftitle, fname, note in figs:
        parts.append(f"<h2>{e(ftitle)}</h2>")
        if fname:
            parts.append(f"<img src='{e(fname)}' alt='{e(ftitle)}'>")
        if note:
            parts.append(f"<p><em>{e(note)}</em></p>")
    parts.append("</body></html>")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")


def main():
    ap = argparse.ArgumentParser(description="MCQ run comparison")
    ap.add_argument("--out", required=True, help="HTML path")
    ap.add_argument("--metrics", required=True, help="comparison.csv")
    ap.add_argument("--title", default="MCQ run comparison")
    ap.add_argument("--configurations", help="configurations.csv: mean and spread per configuration")
    ap.add_argument("--run", nargs=2, action="append", metavar=("LABEL", "SERIES_CSV"), required=True)
    a = ap.parse_args()
    metric_cols, metric_rows = read_csv(a.metrics, ["label"])
    runs = load_runs(a.run)
    plt = import_pyplot("make_comparison")
    out_dir = os.path.dirname(os.path.abspath(a.out))
    figs = make_figures(plt, runs, out_dir)
    conf_rows = read_csv(a.configurations, ["configuration"])[1] if a.configurations else None
    write_html(a.out, a.title, metric_cols, metric_rows, figs, conf_rows)
    print(a.out)


if __name__ == "__main__":
    try:
        main()
    except ReportError as err:
        fail(str(err), 2)
    except Exception as err:  # never dump a traceback on the operator
        fail(f"unexpected {type(err).__name__}: {err}", 3)
