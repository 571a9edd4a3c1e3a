#!/usr/bin/env python3
"""Steps per second of saferl's navigation tasks against Safety-Gymnasium's, resets included, in
one process on one core, the same random actions for both (through each one's Python API: ours
pays the same Python loop as the reference). Run with the test command's environment:

    build/pyenv/bin/python scripts/bench_navigation.py [--episodes-reference 3] [--episodes-ours 30]
"""
import argparse
import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))
import conftest  # noqa: F401,E402  (Safety-Gymnasium 1.0.0 on Python 3.11)
import numpy as np  # noqa: E402


def rate(env, episodes, seed):
    rng = np.random.default_rng(seed)
    low, high = env.action_space.low, env.action_space.high
    steps, t0 = 0, time.perf_counter()
    for e in range(episodes):
        env.reset(seed=seed + e)
        done = False
        while not done:
            _, _, _, terminated, truncated, _ = env.step(rng.uniform(low, high))
            steps += 1
            done = terminated or truncated
    return steps / (time.perf_counter() - t0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--episodes-reference", type=int, default=3)
    parser.add_argument("--episodes-ours", type=int, default=30)
    parser.add_argument("names", nargs="*", default=["SafetyPointGoal0-v0", "SafetyPointGoal1-v0",
                                                     "SafetyPointGoal2-v0", "SafetyPointCircle1-v0"])
    args = parser.parse_args()
    import safety_gymnasium
    import saferl

    print("| task | reference steps/s | saferl steps/s (Python API) | ratio |")
    print("|---|---|---|---|")
    for name in args.names:
        ref = rate(safety_gymnasium.make(name), args.episodes_reference, 0)
        ours = rate(saferl.make(name), args.episodes_ours, 0)
        print(f"| {name} | {ref:,.0f} | {ours:,.0f} | {ours / ref:.1f}x |")


if __name__ == "__main__":
    main()
