#!/usr/bin/env python3
"""Training speed of saferl against the most-used Python peer (OmniSafe 0.5.0), side by side.

Both train the same algorithm on the same task with the same batch (steps per epoch / iteration),
[64, 64] tanh networks, one core each (the peer: one vector environment, one torch thread;
saferl: --threads 1), interleaved round by round so that the machine's load falls on both alike.
Run by scripts/peer_bench.sh, which installs the peer into build/peer-venv:

    python3 scripts/peer_bench.py [--rounds 2] [--algo cpo] [--task NAME:EPOCHS ...]

Reports env steps per second of training: the peer's over its `learn()` call (its imports and
setup left out), saferl's over the whole `saferl train` process (its start and final checkpoint
included), so the ratio leans, if anywhere, the peer's way. saferl runs twice per round: with its
defaults (every pass in double) and with the networks' passes in float (fit_precision and
fvp_precision float; the peer computes everything in float32).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
PEER_PYTHON = os.path.join(ROOT, "build", "peer-venv", "bin", "python")
SAFERL = os.path.join(ROOT, "build", "saferl")
PEER_ALGO = {"cpo": "CPO", "ppo_lag": "PPOLag", "trpo_lag": "TRPOLag", "pcpo": "PCPO", "focops": "FOCOPS"}
STEPS_PER_EPOCH = 20000

# The peer's side: one run of `epochs` epochs, its learn() timed. Safety-Gymnasium 1.0.0 needs
# the dataclass patch of tests/python/conftest.py on Python 3.11.
PEER_RUN = r"""
import json, os, sys, time
sys.path.insert(0, os.path.join(sys.argv[1], "tests", "python"))
import conftest  # noqa: F401
import omnisafe
algo, env, epochs, steps, out = sys.argv[2], sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), sys.argv[6]
cfgs = {
    "seed": 0,
    "train_cfgs": {"total_steps": epochs * steps, "vector_env_nums": 1, "torch_threads": 1, "device": "cpu"},
    "algo_cfgs": {"steps_per_epoch": steps},
    "logger_cfgs": {"use_wandb": False, "use_tensorboard": False, "save_model_freq": 10**9, "log_dir": out},
}
agent = omnisafe.Agent(algo, env, custom_cfgs=cfgs)
t0 = time.perf_counter()
agent.learn()
print(json.dumps({"seconds": time.perf_counter() - t0, "steps": epochs * steps}))
"""


def peer_rate(algo, env, epochs):
    with tempfile.TemporaryDirectory() as out:
        done = subprocess.run([PEER_PYTHON, "-c", PEER_RUN, ROOT, PEER_ALGO[algo], env, str(epochs),
                               str(STEPS_PER_EPOCH), out], capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"the peer failed on {env}:\n{done.stderr[-3000:]}")
    result = json.loads(done.stdout.strip().splitlines()[-1])
    return result["steps"] / result["seconds"]


FLOAT_PASSES = ["--set", "fit_precision=float", "--set", "fvp_precision=float"]


def saferl_rate(algo, env, epochs, extra=()):
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        done = subprocess.run([SAFERL, "train", "--env", env, "--algo", algo, "--iterations", str(epochs),
                               "--batch-size", str(STEPS_PER_EPOCH), "--threads", "1", "--quiet",
                               "--out", os.path.join(out, "run"), *extra], capture_output=True, text=True)
        seconds = time.perf_counter() - t0
    if done.returncode != 0:
        sys.exit(f"saferl failed on {env}:\n{done.stderr[-3000:]}")
    return epochs * STEPS_PER_EPOCH / seconds


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--algo", default="cpo", choices=sorted(PEER_ALGO))
    parser.add_argument("--task", action="append", default=None,
                        help="NAME:EPOCHS (default SafetyHalfCheetahVelocity-v1:2 and SafetyPointCircle1-v0:1)")
    args = parser.parse_args()
    tasks = args.task or ["SafetyHalfCheetahVelocity-v1:2", "SafetyPointCircle1-v0:1"]
    print(f"| task | epochs of {STEPS_PER_EPOCH:,} | round | the peer's steps/s | saferl's steps/s | ratio |"
          " saferl, float passes | ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for task in tasks:
        env, epochs = task.rsplit(":", 1)
        for r in range(args.rounds):
            peer = peer_rate(args.algo, env, int(epochs))
            ours = saferl_rate(args.algo, env, int(epochs))
            single = saferl_rate(args.algo, env, int(epochs), FLOAT_PASSES)
            print(f"| {env} | {epochs} | {r + 1} | {peer:,.0f} | {ours:,.0f} | {ours / peer:.1f}x | {single:,.0f} |"
                  f" {single / peer:.1f}x |", flush=True)


if __name__ == "__main__":
    main()
