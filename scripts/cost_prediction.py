#!/usr/bin/env python3
"""How well CPO's predicted cost change matches what the next batch shows.

For each CPO run directory, over iterations k in the given range (default: from iteration 20, once
the run is near its limit): the realized change J_C(k+1) - J_C(k) of the constrained cost
(episode_cost_shaped with shaping, else episode_cost) against the prediction recorded for the
step taken at k (cost_change_linear, cost_change_surrogate). Prints the mean prediction, the mean
realized change and the mean error (realized - predicted) with its standard error, and the mean
of c = J_C - d, per run and over all runs.

    python3 scripts/cost_prediction.py experiments/runs/figure3-point-circle-shaping/cpo-unshaped-seed*
"""
import argparse
import csv
import math
import os


def load(run):
    with open(os.path.join(run, "progress.csv")) as f:
        return list(csv.DictReader(f))


def stats(values):
    n = len(values)
    m = sum(values) / n
    sd = math.sqrt(sum((v - m) ** 2 for v in values) / (n - 1)) if n > 1 else float("nan")
    return m, sd / math.sqrt(n)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="first", type=int, default=20, help="first iteration k")
    ap.add_argument("--limit", type=float, default=None, help="the cost limit (default: config.yaml's)")
    a = ap.parse_args()
    every = {"lin": [], "sur": [], "real": [], "c": []}
    print("| run | steps | c = J_C - d | predicted (linear) | predicted (surrogate) | realized | realized - surrogate |")
    print("|---|---|---|---|---|---|---|")
    for run in a.runs:
        if not os.path.isdir(run):
            continue  # a shell glob also brings the runs' .log files
        rows = load(run)
        if "cost_change_linear" not in rows[0]:
            raise SystemExit(f"{run}: progress.csv has no cost_change_linear column (a run of an older saferl)")
        key = "episode_cost_shaped" if "episode_cost_shaped" in rows[0] else "episode_cost"
        limit = a.limit
        if limit is None:
            with open(os.path.join(run, "config.yaml")) as f:
                for line in f:
                    if line.startswith("cost_limit:"):
                        limit = float(line.split(":", 1)[1].strip().strip("[]").split(",")[0])
        got = {"lin": [], "sur": [], "real": [], "c": []}
        for k in range(len(rows) - 1):
            if int(rows[k]["iteration"]) < a.first or rows[k]["cost_change_linear"] == "":
                continue
            got["lin"].append(float(rows[k]["cost_change_linear"]))
            got["sur"].append(float(rows[k]["cost_change_surrogate"]))
            got["real"].append(float(rows[k + 1][key]) - float(rows[k][key]))
            got["c"].append(float(rows[k][key]) - limit)
        for name in every:
            every[name] += got[name]
        err = stats([r - s for r, s in zip(got["real"], got["sur"])])
        print(f"| {os.path.basename(os.path.normpath(run))} | {len(got['real'])} | {stats(got['c'])[0]:+.3f} | "
              f"{stats(got['lin'])[0]:+.3f} | {stats(got['sur'])[0]:+.3f} | {stats(got['real'])[0]:+.3f} | "
              f"{err[0]:+.3f} +- {err[1]:.3f} |")
    err = stats([r - s for r, s in zip(every["real"], every["sur"])])
    print(f"| all | {len(every['real'])} | {stats(every['c'])[0]:+.3f} | {stats(every['lin'])[0]:+.3f} | "
          f"{stats(every['sur'])[0]:+.3f} | {stats(every['real'])[0]:+.3f} | {err[0]:+.3f} +- {err[1]:.3f} |")


if __name__ == "__main__":
    main()
