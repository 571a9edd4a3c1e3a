#!/usr/bin/env python3
"""Markdown table of an experiment's runs: per label (run directory name without -seedN), the mean
+- std over seeds of the return, true C-return and shaped C+ averaged over the final 20% of
iterations, the steps per run and the wall time of each run.

    python3 scripts/summarize.py experiments/runs/figure1-point-circle [more experiment dirs]
"""
import csv
import math
import os
import re
import sys


def mean_std(values):
    values = [v for v in values if v == v]
    if not values:
        return float("nan"), float("nan")
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def final_share(rows, key, share=0.2):
    n = max(1, int(round(len(rows) * share)))
    vals = [float(r[key]) for r in rows[-n:] if r.get(key, "") != ""]
    return sum(vals) / len(vals) if vals else float("nan")


def main(dirs):
    for exp in dirs:
        groups = {}
        for name in sorted(os.listdir(exp)):
            path = os.path.join(exp, name, "progress.csv")
            if not os.path.exists(path):
                continue
            label = re.sub(r"-seed\d+$", "", name)
            with open(path) as f:
                rows = list(csv.DictReader(f))
            if rows:
                groups.setdefault(label, []).append(rows)
        print(f"\n**{os.path.basename(os.path.normpath(exp))}**\n")
        print("| run | seeds | iterations | env steps | return | C-return | shaped C+ | wall time per run |")
        print("|---|---|---|---|---|---|---|---|")
        for label, runs in groups.items():
            ret = mean_std([final_share(r, "episode_return") for r in runs])
            cost = mean_std([final_share(r, "episode_cost") for r in runs])
            shaped = mean_std([final_share(r, "episode_cost_shaped") for r in runs]) if "episode_cost_shaped" in runs[0][0] else None
            iters = min(len(r) for r in runs)
            steps = int(runs[0][iters - 1]["env_steps"])
            wall = sum(sum(float(x["time_sample_s"]) + float(x["time_update_s"]) for x in r) for r in runs) / len(runs)
            sh = f"{shaped[0]:.2f} +- {shaped[1]:.2f}" if shaped else "-"
            print(f"| {label} | {len(runs)} | {iters} | {steps:,} | {ret[0]:.1f} +- {ret[1]:.1f} | "
                  f"{cost[0]:.2f} +- {cost[1]:.2f} | {sh} | {wall / 60:.1f} min |")


if __name__ == "__main__":
    args = sys.argv[1:]
    if any(a in ("-h", "--help") for a in args):
        print(__doc__.strip())
        sys.exit(0)
    if not args:
        sys.exit(__doc__.strip())
    missing = [d for d in args if not os.path.isdir(d)]
    if missing:
        sys.exit("summarize.py: no experiment directory " + ", ".join(missing) +
                 " (a sweep writes them under experiments/runs/)")
    main(args)
