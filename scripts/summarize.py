#!/usr/bin/env python3
"""Markdown table of an experiment's runs: per label (run directory name without -seedN), the mean
+- std over seeds of the return, true C-return and shaped C+ averaged over the final 20% of
iterations, the steps per run, the wall time of each run, and per run (seed by seed) the share of
its iterations after the 50th whose C-return is above 1.2 times the limit ("throughout training").

    python3 scripts/summarize.py experiments/runs/figure1-point-circle [more experiment dirs]
    python3 scripts/summarize.py --check docs/RESULTS.md    # its tables equal what their data gives
    python3 scripts/summarize.py --update docs/RESULTS.md   # rewrites them from their data

In a Markdown file, a table made by this script sits between the lines
    <!-- summarize: EXPERIMENT_DIR [more] -->
    <!-- end summarize -->
(directories relative to the repository's root); --check fails, naming the table, where the file's
text differs from what the script prints from the committed data.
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


def cost_limit(run_dir):
    """the sum of the run's cost limits, from its config.yaml (a flow list or one number)"""
    path = os.path.join(run_dir, "config.yaml")
    if not os.path.exists(path):
        return float("nan")
    with open(path) as f:
        for line in f:
            if line.startswith("cost_limit:"):
                value = line.split(":", 1)[1].strip().strip("[]")
                return sum(float(v) for v in value.split(",") if v.strip())
    return float("nan")


def share_over(rows, limit, after=50, factor=1.2):
    """the share of the iterations after `after` whose true C-return exceeds factor x limit"""
    later = [float(r["episode_cost"]) for r in rows[after:] if r.get("episode_cost", "") != ""]
    if not later or limit != limit:
        return None
    return sum(c > factor * limit for c in later) / len(later)


def table(dirs):
    out = []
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
                groups.setdefault(label, []).append((rows, cost_limit(os.path.join(exp, name))))
        out.append(f"\n**{os.path.basename(os.path.normpath(exp))}**\n")
        out.append("| run | seeds | iterations | env steps | return | C-return | shaped C+ | wall time per run | "
                   "iterations > 1.2 x limit after the 50th (per seed) |")
        out.append("|---|---|---|---|---|---|---|---|---|")
        for label, kept in groups.items():
            runs = [rows for rows, _ in kept]
            shares = [share_over(rows, limit) for rows, limit in kept]
            over = " / ".join(f"{100 * x:.0f}%" for x in shares) if all(x is not None for x in shares) else "-"
            ret = mean_std([final_share(r, "episode_return") for r in runs])
            cost = mean_std([final_share(r, "episode_cost") for r in runs])
            shaped = mean_std([final_share(r, "episode_cost_shaped") for r in runs]) if "episode_cost_shaped" in runs[0][0] else None
            iters = min(len(r) for r in runs)
            steps = int(runs[0][iters - 1]["env_steps"])
            wall = sum(sum(float(x["time_sample_s"]) + float(x["time_update_s"]) for x in r) for r in runs) / len(runs)
            sh = f"{shaped[0]:.2f} +- {shaped[1]:.2f}" if shaped else "-"
            longest = max(len(r) for r in runs)
            # seeds at different iterations (a sweep under way): the row says so, min to max
            its = f"{iters}" if longest == iters else f"{iters}-{longest} (unequal)"
            out.append(f"| {label} | {len(runs)} | {its} | {steps:,} | {ret[0]:.1f} +- {ret[1]:.1f} | "
                       f"{cost[0]:.2f} +- {cost[1]:.2f} | {sh} | {wall / 60:.1f} min | {over} |")
    return "\n".join(out) + "\n"


BEGIN = re.compile(r"^<!-- summarize: (.+?) -->$")
END = "<!-- end summarize -->"
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def regenerate(path):
    """the Markdown file with each marked table made anew; the tables' names"""
    lines = open(path).read().split("\n")
    out, names, i = [], [], 0
    while i < len(lines):
        out.append(lines[i])
        match = BEGIN.match(lines[i])
        i += 1
        if not match:
            continue
        dirs = match.group(1).split()
        names.append(" ".join(dirs))
        missing = [d for d in dirs if not os.path.isdir(os.path.join(ROOT, d))]
        if missing:
            sys.exit(f"{path}: the table of {' '.join(dirs)} names missing directories: {', '.join(missing)}")
        end = next((j for j in range(i, len(lines)) if lines[j] == END), None)
        if end is None:
            sys.exit(f"{path}: the table of {' '.join(dirs)} has no '{END}' line")
        out.extend(table([os.path.join(ROOT, d) for d in dirs]).strip("\n").split("\n"))
        out.append(END)
        i = end + 1
    return "\n".join(out), names


def check(path, update):
    text = open(path).read()
    made, names = regenerate(path)
    if update:
        if made != text:
            open(path, "w").write(made)
        print(f"{path}: {len(names)} table(s) written from their data")
        return 0
    if made == text:
        print(f"{path}: {len(names)} table(s), each what its data gives")
        return 0
    old, new = text.split("\n"), made.split("\n")
    first = next(k for k in range(min(len(old), len(new))) if old[k] != new[k]) if old[:len(new)] != new[:len(old)] else min(len(old), len(new))
    print(f"{path}: a table differs from what its data gives, from line {first + 1}:\n"
          f"  file:   {old[first] if first < len(old) else '(end)'}\n  script: {new[first] if first < len(new) else '(end)'}\n"
          f"(python3 scripts/summarize.py --update {path} rewrites the tables)")
    return 1


def main(dirs):
    sys.stdout.write(table(dirs))


if __name__ == "__main__":
    args = sys.argv[1:]
    if any(a in ("-h", "--help") for a in args):
        print(__doc__.strip())
        sys.exit(0)
    if not args:
        sys.exit(__doc__.strip())
    if args[0] in ("--check", "--update"):
        if len(args) != 2:
            sys.exit("summarize.py " + args[0] + " FILE.md")
        sys.exit(check(args[1], args[0] == "--update"))
    missing = [d for d in args if not os.path.isdir(d)]
    if missing:
        sys.exit("summarize.py: no experiment directory " + ", ".join(missing) +
                 " (a sweep writes them under experiments/runs/)")
    main(args)
