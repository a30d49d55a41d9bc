#!/usr/bin/env python3
"""Unit tests of the study harness (ground/report/study.py), without flying:
the study file's checks name the file, line and field; the budget is set in
the plan; the aggregation is the mean and spread over seeds; and the results
checker finds a folder's inconsistencies (a falling coverage, a volume that is
not the run's, a mean that is not its runs')."""
import csv
import os
import shutil
import sys
import tempfile
import unittest

SRC = os.environ.get("MCQ_SOURCE_DIR") or os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "ground", "report"))
import study  # noqa: E402


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


class StudyFile(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="mcq_study_")
        write(os.path.join(self.dir, "w.yaml"), "name: w\n")
        write(os.path.join(self.dir, "s.yaml"), "name: s\nworld: w.yaml\nplan: p.yaml\n")
        write(os.path.join(self.dir, "p.yaml"), "plan_id: p\nversion: 1\ntime_budget_s: 900   # budget\n")

    def tearDown(self):
        shutil.rmtree(self.dir)

    def load(self, text):
        path = os.path.join(self.dir, "study.yaml")
        write(path, text)
        return study.load_study(path, self.dir)

    GOOD = ("study: t\nbase_scenario: s.yaml\nstrategies: [incremental_frontier, graph_based]\n"
            "worlds:\n  - {label: w, world: w.yaml}\nseeds: [1, 2]\nbudgets_s: [600, 900]\n")

    def test_a_good_file_loads_with_defaults(self):
        s = self.load(self.GOOD)
        self.assertEqual(s["strategies"], ["incremental_frontier", "graph_based"])
        self.assertEqual(s["seeds"], [1, 2])
        self.assertEqual(s["budgets_s"], [600.0, 900.0])
        self.assertEqual(s["ours"], "incremental_frontier")
        self.assertEqual(s["map_snapshot_every_s"], 30.0)
        self.assertEqual(s["worlds"][0]["world"], os.path.join(self.dir, "w.yaml"))
        self.assertEqual(len(list(study.configurations(s))), 2 * 1 * 2 * 2)

    def expect_error(self, text, *parts):
        with self.assertRaises(study.StudyError) as c:
            self.load(text)
        msg = str(c.exception)
        for p in parts:
            self.assertIn(p, msg)
        return msg

    def test_errors_name_file_line_and_field(self):
        path = os.path.join(self.dir, "study.yaml")
        self.expect_error(self.GOOD.replace("graph_based", "gbplanner"), f"{path}:3: strategies[1]: unknown strategy")
        self.expect_error(self.GOOD + "budget: 5\n", f"{path}:8: budget: unknown field")
        self.expect_error(self.GOOD.replace("seeds: [1, 2]", "seeds: [1, x]"), f"{path}:6: seeds[1]")
        self.expect_error(self.GOOD.replace("[600, 900]", "[600, 7200]"), f"{path}:7: budgets_s[1]")
        self.expect_error(self.GOOD.replace("w.yaml}", "nowhere.yaml}"), f"{path}:5: worlds[0].world: no such file")
        self.expect_error(self.GOOD + "ours: nearest_frontier\n", "ours: 'nearest_frontier' is not one of")
        self.expect_error(self.GOOD + "map_snapshot_every_s: 0.1\n", "map_snapshot_every_s: must be in")
        self.expect_error(self.GOOD.replace("seeds: [1, 2]", "seeds: [1, 1]"), "seed 1 given twice")
        self.expect_error("study: t\n", "base_scenario: required", "worlds: required")
        with self.assertRaises(study.StudyError):
            self.load("study: [unclosed\n")

    def test_budget_is_set_in_the_plan(self):
        self.assertEqual(study.budget_plan_text("a: 1\ntime_budget_s: 900   # budget\nb: 2\n", 600),
                         "a: 1\ntime_budget_s: 600   # budget\nb: 2\n")
        self.assertEqual(study.budget_plan_text("plan_id: p\n", 1800), "plan_id: p\ntime_budget_s: 1800\n")
        # A nested key of the same name is not the plan's budget.
        self.assertIn("  time_budget_s: 5\ntime_budget_s: 60", study.budget_plan_text("x:\n  time_budget_s: 5\n", 60))


def fake_results(out, cov_rows, explored=100.0, summary_explored=100.0):
    """A results folder as the study writes it, for one run."""
    run_dir = os.path.join(out, "runs", "r1")
    write(os.path.join(run_dir, "summary.txt"), "outcome: landed\nverdict: PASS\n")
    write(os.path.join(run_dir, "flight", "summary.txt"), f"explored_volume_m3: {summary_explored}\n")
    write(os.path.join(run_dir, "coverage_summary.txt"), "truth_cells: 1000\n")
    write(os.path.join(run_dir, "coverage.csv"),
          "t_s,known_truth_cells,coverage_fraction\n" + "".join(f"{t},{k},{k / 1000}\n" for t, k in cov_rows))
    row = {c: "nan" for c in study.RUN_COLUMNS}
    row.update({"label": "r1", "strategy": "incremental_frontier", "world": "w", "seed": "1", "budget_s": "40",
                "run_dir": run_dir, "truth_cells": "1000", "explored_final_m3": str(explored),
                "summary_explored_m3": str(summary_explored), "coverage_final": str(cov_rows[-1][1] / 1000)})
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, study.RUN_COLUMNS)
        w.writeheader()
        w.writerow(row)
    runs = [{"strategy": "incremental_frontier", "world": "w", "budget_s": 40.0, "outcome": "landed",
             "collisions": 0.0, "explored_final_m3": explored, "coverage_final": cov_rows[-1][1] / 1000,
             "energy_per_m3_J": float("nan")}]
    s = {"worlds": [{"label": "w"}], "budgets_s": [40.0], "strategies": ["incremental_frontier"]}
    agg = study.aggregate(s, runs)
    cols = ["strategy", "world", "budget_s", "runs", "landed", "with_contact"] + \
        [m[0] + sfx for m in study.METRICS for sfx in ("_mean", "_std", "_n", "_min", "_max")]
    study.write_csv(os.path.join(out, "results.csv"), agg, cols)
    study.write_csv(os.path.join(out, "coverage_over_time.csv"),
                    [{"strategy": "incremental_frontier", "world": "w", "budget_s": 40.0, "t_s": float(t),
                      "coverage_mean": k / 1000, "seeds": 1} for t, k in cov_rows],
                    ["strategy", "world", "budget_s", "t_s", "coverage_mean", "seeds"])
    write(os.path.join(out, "distance_over_time.csv"), "strategy\n")
    hist = []
    for q in ("forward_velocity_m_s", "fwd_accel_m_s2"):
        hist += [{"strategy": "incremental_frontier", "world": "w", "budget_s": 40.0, "quantity": q,
                  "lo": float("-inf"), "hi": 0.0, "samples": 1, "share": 0.25},
                 {"strategy": "incremental_frontier", "world": "w", "budget_s": 40.0, "quantity": q,
                  "lo": 0.0, "hi": float("inf"), "samples": 3, "share": 0.75}]
    study.write_csv(os.path.join(out, "histograms.csv"), hist,
                    ["strategy", "world", "budget_s", "quantity", "lo", "hi", "samples", "share"])
    write(os.path.join(out, "results.md"), "# results\n")
    write(os.path.join(out, "study.txt"), "study: t\n")
    return agg


class ResultsCheck(unittest.TestCase):
    def setUp(self):
        self.out = tempfile.mkdtemp(prefix="mcq_study_out_")

    def tearDown(self):
        shutil.rmtree(self.out)

    def test_a_consistent_folder_passes(self):
        agg = fake_results(self.out, [(10, 200), (20, 600), (35, 950)])
        self.assertEqual(agg[0]["runs"], 1)
        self.assertAlmostEqual(agg[0]["explored_final_m3_mean"], 100.0)
        self.assertEqual(study.check_results(self.out), [])

    def test_falling_coverage_is_found(self):
        fake_results(self.out, [(10, 200), (20, 600), (35, 500)])
        problems = study.check_results(self.out)
        self.assertTrue(any("coverage falls from 0.6 to 0.5" in p for p in problems), problems)

    def test_a_volume_that_is_not_the_runs_is_found(self):
        fake_results(self.out, [(10, 200)], explored=100.0, summary_explored=250.0)
        problems = study.check_results(self.out)
        self.assertTrue(any("explored volume 100.0 m^3 in the results but 250.0" in p for p in problems), problems)

    def test_a_missing_file_is_found(self):
        fake_results(self.out, [(10, 200)])
        os.remove(os.path.join(self.out, "runs", "r1", "coverage_summary.txt"))
        os.remove(os.path.join(self.out, "histograms.csv"))
        self.assertEqual(study.check_results(self.out), ["missing histograms.csv"])


class ResultsMarkdown(unittest.TestCase):
    def test_ours_against_each_baseline_with_ratios_and_losses(self):
        s = {"name": "t", "description": "", "path": "/x/study.yaml", "ours": "incremental_frontier",
             "strategies": ["incremental_frontier", "nearest_frontier", "graph_based"],
             "worlds": [{"label": "w"}], "budgets_s": [600.0]}
        runs = []
        for st, vol, energy in (("incremental_frontier", 1000.0, 5.0), ("nearest_frontier", 800.0, 4.0),
                                ("graph_based", 500.0, 6.0)):
            for seed in (1, 2):
                runs.append({"strategy": st, "world": "w", "budget_s": 600.0, "outcome": "landed",
                             "collisions": 0.0, "explored_final_m3": vol + seed, "energy_per_m3_J": energy})
        agg = study.aggregate(s, runs)
        self.assertEqual(len(agg), 3)
        self.assertAlmostEqual(agg[0]["explored_final_m3_mean"], 1001.5)
        self.assertAlmostEqual(agg[0]["explored_final_m3_std"], 0.7071067811865476)
        flown = {"flown": s["strategies"], "skipped": [], "runs": [], "truths": {}, "comparisons": {}}
        md = study.results_markdown(s, flown, runs, agg, "", ["./mcq", "study"])
        self.assertIn("| metric | incremental_frontier (ours) | nearest_frontier | graph_based | "
                      "ours / nearest_frontier | ours / graph_based |", md)
        self.assertIn("| explored volume at the end [m^3] | 1,002 +- 0.707 (n=2) | 802 +- 0.707 (n=2) | "
                      "502 +- 0.707 (n=2) | 1.25 | 2.00 |", md)
        # Ours spends more energy per m^3 than nearest-frontier: said plainly.
        losses = md[md.index("## Where ours loses"):]
        self.assertIn("energy per explored m^3: ours 5.00 against nearest_frontier 4.00", losses)
        self.assertNotIn("against graph_based", losses.split("## Commands")[0])
        self.assertIn("| runs landed / with contact | 2 of 2 / 0 | 2 of 2 / 0 | 2 of 2 / 0 |", md)

    def test_skipped_strategies_are_named(self):
        s = {"name": "t", "description": "", "path": "/x/study.yaml", "ours": "incremental_frontier",
             "strategies": ["incremental_frontier", "graph_based"], "worlds": [{"label": "w"}], "budgets_s": [60.0]}
        flown = {"flown": ["incremental_frontier"], "skipped": ["graph_based"], "runs": [], "truths": {},
                 "comparisons": {}}
        md = study.results_markdown(s, flown, [], [], "", ["./mcq", "study"])
        self.assertIn("**Skipped strategies:** graph_based", md)
        self.assertIn("No baseline was flown", md)


class Aggregation(unittest.TestCase):
    def test_mean_and_sample_spread_over_seeds(self):
        m, sd, n, lo, hi = study.mean_std([1.0, 2.0, 3.0, float("nan")])
        self.assertEqual((m, n, lo, hi), (2.0, 3, 1.0, 3.0))
        self.assertAlmostEqual(sd, 1.0)
        self.assertEqual(study.mean_std([5.0])[1], 0.0)
        self.assertEqual(study.mean_std([])[2], 0)

    def test_coverage_holds_from_a_snapshot_on(self):
        self.assertTrue(study.step_at([10, 20], [0.1, 0.5], 5) != study.step_at([10, 20], [0.1, 0.5], 5))  # nan
        self.assertEqual(study.step_at([10, 20], [0.1, 0.5], 15), 0.1)
        self.assertEqual(study.step_at([10, 20], [0.1, 0.5], 99), 0.5)
        self.assertAlmostEqual(study.interp_at([0, 10], [0.0, 5.0], 4), 2.0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
