#!/usr/bin/env python3
"""The peer (OmniSafe 0.5.0) and saferl's `preset: omnisafe`, side by side at a short budget.

Trains each algorithm on each task for a few epochs of 20,000 steps with seeds 0..N-1, in both
libraries, keeps every run's progress.csv (the peer's as it writes it) under
experiments/results/peer-side-by-side/, and prints per epoch the mean +- std over seeds of the
episode cost and return, the update's KL and, for CPO, the count of each case:

    bash scripts/peer_bench.sh --help          # installs the peer into build/peer-venv first
    python3 scripts/peer_side_by_side.py run --side peer   [--algo cpo ppo_lag] [--env ...]
    python3 scripts/peer_side_by_side.py run --side saferl [--algo cpo ppo_lag] [--env ...]
    python3 scripts/peer_side_by_side.py compare

What is compared with what, read from the peer's code:
  - the peer's Metrics/EpCost and EpRet are the mean of its last 50 finished episodes (its logger's
    window), not of the epoch's: saferl's side is compared on episode_cost_window and
    episode_return_window (the same window, written with cost_window 50, which the preset sets);
  - the peer's CPO Train/KL is its line search's last mean KL averaged over action dimensions
    (kl_divergence(...).mean() over a batch x action tensor), its PPO-Lag Train/KL the mean over the
    batch of the KL summed over action dimensions after the last epoch: saferl's kl is the same
    quantity in each (the preset averages CPO's trust region over the dimensions);
  - the peer's CPO case is Misc/OptimCase, numbered as saferl's cpo_case, with its case 4 (a cost
    gradient below 1e-6 and the policy feasible: a TRPO step) counted apart.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PEER_PYTHON = os.path.join(ROOT, "build", "peer-venv", "bin", "python")
SAFERL = os.path.join(ROOT, "build", "saferl")
OUT = os.path.join(ROOT, "experiments", "results", "peer-side-by-side")
PEER_ALGO = {"cpo": "CPO", "ppo_lag": "PPOLag"}
ACTIONS = {"SafetyPointGoal1-v0": 2, "SafetyHalfCheetahVelocity-v1": 6}
STEPS = 20000

PEER_RUN = r"""
import json, os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "tests", "python"))
import conftest  # noqa: F401  (Safety-Gymnasium 1.0.0 on Python 3.11)
import omnisafe
algo, env, epochs, steps, seed, out = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6]), sys.argv[7]
cfgs = {
    "seed": seed,
    "train_cfgs": {"total_steps": epochs * steps, "vector_env_nums": 1, "torch_threads": 1, "device": "cpu"},
    "algo_cfgs": {"steps_per_epoch": steps},
    "logger_cfgs": {"use_wandb": False, "use_tensorboard": False, "save_model_freq": 10**9, "log_dir": out},
}
omnisafe.Agent(algo, env, custom_cfgs=cfgs).learn()
print(json.dumps(cfgs))
"""


def run_dir(side, algo, env, seed):
    return os.path.join(OUT, f"{side}-{algo}-{env}-seed{seed}")


def run_peer(algo, env, epochs, seed):
    dest = run_dir("peer", algo, env, seed)
    if os.path.exists(os.path.join(dest, "progress.csv")):
        return
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([PEER_PYTHON, "-c", PEER_RUN, ROOT, PEER_ALGO[algo], env, str(epochs), str(STEPS),
                               str(seed), out], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"the peer failed on {algo} {env} seed {seed}:\n{done.stderr[-3000:]}")
        found = [os.path.join(d, "progress.csv") for d, _, files in os.walk(out) if "progress.csv" in files]
        os.makedirs(dest, exist_ok=True)
        shutil.copy(found[0], os.path.join(dest, "progress.csv"))
        with open(os.path.join(dest, "custom_cfgs.json"), "w") as f:
            f.write(done.stdout.strip().splitlines()[-1] + "\n")


def run_saferl(algo, env, epochs, seed):
    dest = run_dir("saferl", algo, env, seed)
    if os.path.exists(os.path.join(dest, "progress.csv")):
        return
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([SAFERL, "train", "--env", env, "--algo", algo, "--seed", str(seed), "--iterations",
                               str(epochs), "--batch-size", str(STEPS), "--threads", "1", "--quiet", "--set",
                               "preset=omnisafe", "--out", os.path.join(out, "run")], capture_output=True, text=True)
        if done.returncode != 0:
            sys.exit(f"saferl failed on {algo} {env} seed {seed}:\n{done.stderr[-3000:]}")
        os.makedirs(dest, exist_ok=True)
        for name in ("progress.csv", "config.yaml"):
            shutil.copy(os.path.join(out, "run", name), os.path.join(dest, name))


def column(path, key):
    with open(path) as f:
        return [float(r[key]) if r.get(key, "") != "" else float("nan") for r in csv.DictReader(f)]


def mean_std(values):
    values = [v for v in values if v == v]
    if not values:
        return float("nan"), float("nan")
    m = sum(values) / len(values)
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / len(values))


def compare(algos, envs, seeds):
    keys = {"peer": {"cost": "Metrics/EpCost", "return": "Metrics/EpRet", "kl": "Train/KL", "case": "Misc/OptimCase"},
            "saferl": {"cost": "episode_cost_window", "return": "episode_return_window", "kl": "kl", "case": "cpo_case"}}
    for algo in algos:
        for env in envs:
            series = {}
            for side in ("peer", "saferl"):
                for key in ("cost", "return", "kl", "case"):
                    if key == "case" and algo != "cpo":
                        continue
                    runs = []
                    for seed in range(seeds):
                        path = os.path.join(run_dir(side, algo, env, seed), "progress.csv")
                        if os.path.exists(path):
                            values = column(path, keys[side][key])
                            runs.append(values)
                    series[side, key] = runs
            if not series["peer", "cost"] or not series["saferl", "cost"]:
                print(f"\n{algo} on {env}: runs missing (peer {len(series['peer', 'cost'])}, "
                      f"saferl {len(series['saferl', 'cost'])})")
                continue
            print(f"\n**{algo} on {env}** ({len(series['peer', 'cost'])} peer and {len(series['saferl', 'cost'])} "
                  f"saferl seeds; mean +- std over seeds)\n")
            print("| epoch | peer cost | saferl cost | peer return | saferl return | peer KL | saferl KL |"
                  + (" peer cases 0/1/2/3/4 | saferl cases 0/1/2/3/4 |" if algo == "cpo" else ""))
            print("|---|---|---|---|---|---|---|" + ("---|---|" if algo == "cpo" else ""))
            epochs = min(len(r) for side in ("peer", "saferl") for r in series[side, "cost"])
            for e in range(epochs):
                cells = []
                for key in ("cost", "return", "kl"):
                    for side in ("peer", "saferl"):
                        m, s = mean_std([r[e] for r in series[side, key]])
                        cells.append(f"{m:.4f} +- {s:.4f}" if key == "kl" else f"{m:.2f} +- {s:.2f}")
                if algo == "cpo":
                    for side in ("peer", "saferl"):
                        counts = [sum(1 for r in series[side, "case"] if int(r[e]) == c) for c in range(5)]
                        cells.append("/".join(map(str, counts)))
                print(f"| {e + 1} | " + " | ".join(cells) + " |")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("what", choices=["run", "compare"])
    parser.add_argument("--side", choices=["peer", "saferl"])
    parser.add_argument("--algo", nargs="+", default=["cpo", "ppo_lag"], choices=sorted(PEER_ALGO))
    parser.add_argument("--env", nargs="+", default=sorted(ACTIONS), choices=sorted(ACTIONS))
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--epochs", type=int, default=10)
    a = parser.parse_args()
    if a.what == "compare":
        compare(a.algo, a.env, a.seeds)
        return
    if a.side is None:
        sys.exit("run needs --side peer or --side saferl")
    if a.side == "peer" and not os.access(PEER_PYTHON, os.X_OK):
        sys.exit(f"{PEER_PYTHON}: install the peer first (bash scripts/peer_bench.sh --help)")
    for algo in a.algo:
        for env in a.env:
            for seed in range(a.seeds):
                (run_peer if a.side == "peer" else run_saferl)(algo, env, a.epochs, seed)
                print(f"{a.side} {algo} {env} seed {seed}: done", flush=True)


if __name__ == "__main__":
    main()
