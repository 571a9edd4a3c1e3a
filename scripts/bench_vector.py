#!/usr/bin/env python3
"""Steps per second of saferl.make_vec against Safety-Gymnasium's own vector environment
(SafetySyncVectorEnv, Gymnasium's SyncVectorEnv with the cost) over its environments and against one saferl environment stepped from Python, the same number of
copies, random actions, in one run on this machine; and against the C++ side at make_vec's
thread count (`saferl bench`: the environments stepped in C++, and the trainer's sampler, which
also runs the policy), the mark make_vec is to come within 20% of:

    build/pyenv/bin/python scripts/bench_vector.py [--copies 16] [--seconds 3] [--threads T] [names...]
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))
import conftest  # noqa: F401,E402  (Safety-Gymnasium 1.0.0 on Python 3.11)
import numpy as np  # noqa: E402


def timed(step, seconds, per_call):
    calls, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        step()
        calls += 1
    return calls * per_call / (time.perf_counter() - t0)


def cpp_rates(name, threads, seconds):
    """The C++ environments' and sampler's env steps/s at `threads` threads (saferl bench)."""
    cli = os.path.join(os.path.dirname(__file__), "..", "build", "saferl")
    with tempfile.TemporaryDirectory() as out:
        table = os.path.join(out, "bench.csv")
        subprocess.run([cli, "bench", "--env", name, "--threads", str(threads), "--seconds", str(seconds),
                        "--iterations", "1", "--out", table], check=True, capture_output=True)
        row = next(csv.DictReader(open(table)))
    return float(row["env_steps_s"]), float(row["sampler_steps_s"])


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--copies", type=int, default=16)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--threads", type=int, default=None, help="make_vec's threads (default: its own)")
    parser.add_argument("names", nargs="*", default=["SafetyHalfCheetahVelocity-v1", "SafetyPointCircle1-v0"])
    args = parser.parse_args()
    import safety_gymnasium
    from safety_gymnasium.vector.sync_vector_env import SafetySyncVectorEnv
    import saferl

    n, rng = args.copies, np.random.default_rng(0)
    threads = args.threads or max(1, min(n, os.cpu_count() or 1))
    print(f"| task | saferl.make_vec ({n}, {threads} threads) | one saferl env from Python | the reference's "
          f"SafetySyncVectorEnv ({n}) | ratio | C++ environments ({threads} threads) | C++ sampler ({threads} threads) "
          f"| make_vec / sampler |")
    print("|---|---|---|---|---|---|---|---|")
    for name in args.names:
        vec = saferl.make_vec(name, n, threads=threads)
        vec.reset(seed=0)
        a = vec.single_action_space
        ours_vec = timed(lambda: vec.step(rng.uniform(a.low, a.high, (n, a.shape[0]))), args.seconds, n)
        single = saferl.make(name)
        single.reset(seed=0)

        def one():
            *_, terminated, truncated, _ = single.step(rng.uniform(a.low, a.high))
            if terminated or truncated:
                single.reset()
        ours_one = timed(one, args.seconds, 1)
        ref = SafetySyncVectorEnv([lambda: safety_gymnasium.make(name) for _ in range(n)])
        ref.reset(seed=0)
        ref_vec = timed(lambda: ref.step(rng.uniform(a.low, a.high, (n, a.shape[0]))), args.seconds, n)
        env_rate, sampler = cpp_rates(name, threads, args.seconds)
        print(f"| {name} | {ours_vec:,.0f} | {ours_one:,.0f} | {ref_vec:,.0f} | {ours_vec / ref_vec:.1f}x "
              f"| {env_rate:,.0f} | {sampler:,.0f} | {100 * ours_vec / sampler:.0f}% |", flush=True)


if __name__ == "__main__":
    main()
