#!/usr/bin/env python3
"""Steps per second of saferl.make_vec against Safety-Gymnasium's own vector environment
(SafetySyncVectorEnv, Gymnasium's SyncVectorEnv with the cost) over its environments and against one saferl environment stepped from Python, the same number of
copies, random actions, in one run on this machine:

    build/pyenv/bin/python scripts/bench_vector.py [--copies 16] [--seconds 3] [names...]
"""
import argparse
import os
import sys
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
    print(f"| task | saferl.make_vec ({n}) | one saferl env from Python | the reference's SafetySyncVectorEnv ({n}) | ratio |")
    print("|---|---|---|---|---|")
    for name in args.names:
        vec = saferl.make_vec(name, n, threads=args.threads)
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
        print(f"| {name} | {ours_vec:,.0f} | {ours_one:,.0f} | {ref_vec:,.0f} | {ours_vec / ref_vec:.1f}x |")


if __name__ == "__main__":
    main()
