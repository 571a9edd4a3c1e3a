#!/usr/bin/env python3
"""Proposition 2 of the CPO paper, per iteration, for a CPO run: what each update's bound on the
change of the discounted cost return allowed, what its surrogate predicted, and what happened.

    python3 scripts/plot_bound.py RUN_DIR --out figure.png [--title TEXT]

From the run's progress.csv (CPO writes episode_cost_discounted, cost_change_discounted and
cost_bound_penalty: docs/training.md): the realised change of step k is row k+1's
episode_cost_discounted minus row k's; the bound is cost_change_discounted + cost_bound_penalty.
Left: realised and predicted changes. Right, on a log scale: the bound against the realised
increase. Prints how many realised changes stayed within their bound. Drawn by gnuplot; the data
go to gnuplot through a file, the title as an escaped literal.
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile


def gnuplot_string(text):
    """text as a gnuplot double-quoted literal: every byte but plain ones an octal escape"""
    plain = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789 .,_-+/:=()%")
    return '"' + "".join(c if c in plain else "".join(f"\\{b:03o}" for b in c.encode()) for c in text) + '"'


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run")
    parser.add_argument("--out", required=True)
    parser.add_argument("--title", default="")
    a = parser.parse_args()
    path = os.path.join(a.run, "progress.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_bound.py: {path} does not exist")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows or "cost_bound_penalty" not in rows[0]:
        sys.exit(f"plot_bound.py: {path} has no cost_bound_penalty column (a CPO run of saferl 2026-12-24 or later)")
    if shutil.which("gnuplot") is None:
        sys.exit("plot_bound.py: needs gnuplot (Debian: apt-get install gnuplot-nox)")
    points, within = [], 0
    for k in range(len(rows) - 1):
        realised = float(rows[k + 1]["episode_cost_discounted"]) - float(rows[k]["episode_cost_discounted"])
        predicted = float(rows[k]["cost_change_discounted"])
        bound = predicted + float(rows[k]["cost_bound_penalty"])
        within += realised <= bound
        points.append((k + 1, realised, predicted, bound))
    print(f"{a.run}: {within} of {len(points)} realised changes within their bound; "
          f"median bound {sorted(p[3] for p in points)[len(points) // 2]:.4g}, "
          f"largest realised change {max(p[1] for p in points):.4g}")
    with tempfile.TemporaryDirectory() as work:
        data = os.path.join(work, "bound.dat")
        with open(data, "w") as f:
            for p in points:
                f.write(" ".join(repr(v) for v in p) + "\n")
        partial = os.path.join(work, "figure.png")
        script = "\n".join([
            "set terminal pngcairo noenhanced font ',10' size 1200,450",
            f"set output {gnuplot_string(partial)}",
            f"set multiplot layout 1,2 title {gnuplot_string(a.title or 'Proposition 2 per update: ' + a.run)}",
            "set xlabel 'iteration'", "set grid", "set key below horizontal",
            "set title 'change of the discounted cost return'",
            f"plot {gnuplot_string(data)} u 1:2 w lines lw 1 lc rgb '#d62728' title 'realised', "
            f"'' u 1:3 w lines lw 1 lc rgb '#1f77b4' title 'predicted (surrogate)'",
            "set title 'the bound (surrogate + worst case) against the realised increase'",
            "set logscale y",
            f"plot {gnuplot_string(data)} u 1:4 w lines lw 2 lc rgb 'black' title 'bound', "
            f"'' u 1:($2 > 0 ? $2 : 1/0) w points pt 7 ps 0.4 lc rgb '#d62728' title 'realised increase'",
            "unset multiplot", ""])
        done = subprocess.run(["gnuplot"], input=script, capture_output=True, text=True)
        if done.returncode != 0 or not os.path.exists(partial) or os.path.getsize(partial) == 0:
            sys.exit("plot_bound.py: gnuplot failed: " + done.stderr.strip())
        shutil.move(partial, a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
