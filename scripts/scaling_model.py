#!/usr/bin/env python3
"""How a training iteration would scale past the cores of the machine it was measured on.

Reads the CSV of `saferl bench --out FILE` (its one-rank rows: the per-part seconds at one thread,
and at two threads when measured) and predicts an iteration's seconds at T threads in one process
and at K single-threaded MPI ranks, from the structure of the code:

threads, one process (src/rl/sampler.cpp, src/algos/trust_region.cpp, src/train/trainer.cpp)
  - sampling: the batch's copies are shared by the threads, whole copies each, so it takes
    ceil(copies / T) / copies of the one-thread time (no memory contention assumed);
  - the policy update: a fraction p of it is passes over the batch in 8 fixed column chunks
    (ceil(8 / T) / 8 of the time), the rest (CG's vector algebra, the dual, the line search's
    bookkeeping) is serial; p is fitted to the two-thread row when the CSV has one, else 0.85
    (AntCircle's, docs/PERFORMANCE.md);
  - the fits: each value network and each failure predictor is one sequential task (an Adam step
    per minibatch; with value_fit trust_region one CG step on the batch), the tasks run side by
    side, so their wall time is the longest-first schedule of 1 + m value tasks and the
    predictors on T threads: never below one task;
  - the rest (advantages, normaliser, the predictor's predictions) serial.

MPI ranks, one thread each (src/mpi, the traffic table of docs/PERFORMANCE.md)
  - every part is split by rank (the copies whole, as above; the fits split each minibatch), plus
    an Adam step per minibatch that every rank repeats (c_adam seconds per parameter);
  - every allreduce costs alpha ceil(log2 K) + 2 (K - 1) / K * bytes / beta.

Prints the table for 1, 2, 4, ..., 64 cores. With --check, also compares the model at the
CSV's own measured points (2 threads) with the measurement.
"""

import argparse
import csv
import math
import sys

CHUNKS = 8  # the trust region's column chunks (src/algos/trust_region.cpp, kChunks)
# value_fit trust_region's CG iterations (src/rl/value_function.cpp, kCgIterations) and the line
# search tries assumed (up to 15; the first is taken when the step is within the KL bound)
TR_CG, TR_LINE_SEARCH = 10, 1


def number(row, key, cast=float):
    try:
        return cast(row[key])
    except (KeyError, ValueError):
        sys.exit(f"scaling_model: the CSV has no usable '{key}' column: make it with this version's saferl bench --out")


def longest_first(tasks, workers):
    """Wall time of tasks run side by side on `workers` threads, longest first (a greedy schedule)."""
    loads = [0.0] * max(1, workers)
    for t in sorted(tasks, reverse=True):
        i = loads.index(min(loads))
        loads[i] += t
    return max(loads)


class Iteration:
    def __init__(self, row, policy_parallel=None, copies=None):
        self.env = row["env"]
        self.batch = number(row, "batch", int)
        self.copies = number(row, "copies", int)
        self.m = number(row, "constraints", int)
        self.predictors = number(row, "predictors", int)
        self.P = number(row, "policy_parameters", int)
        self.V = number(row, "value_parameters", int)
        self.Q = number(row, "predictor_parameters", int)
        self.minibatch = number(row, "value_minibatch", int)
        self.epochs = number(row, "value_epochs", int)
        self.cg = number(row, "cg_iterations", int)
        # the critics' fit (a CSV of before the column: minibatch Adam, the only one then)
        self.value_fit = row.get("value_fit") or "adam"
        if self.value_fit not in ("adam", "trust_region"):
            sys.exit(f"scaling_model: value_fit '{self.value_fit}' is neither adam nor trust_region")
        self.shaping_steps = number(row, "shaping_steps", int)
        self.sample = number(row, "sample_s")
        self.shaping = number(row, "shaping_s")
        self.advantages = number(row, "advantages_s")
        self.policy = number(row, "policy_s")
        self.value = number(row, "value_s")
        update = number(row, "update_s")
        # what the parts do not name (normaliser, bookkeeping): serial
        self.other = max(0.0, update - self.shaping - self.advantages - self.policy - self.value)
        self.p = 0.85 if policy_parallel is None else policy_parallel
        # more copies (config key envs) of shorter segments: the same steps, shared by more workers
        self.measured_copies = self.copies
        if copies is not None:
            self.copies = copies

    def measured_total(self):
        return self.sample + self.shaping + self.advantages + self.policy + self.value + self.other

    def fit_tasks(self):
        value_task = self.value / (1 + self.m)
        tasks = [value_task] * (1 + self.m)
        if self.predictors:
            tasks += [self.shaping / self.predictors] * self.predictors
        return tasks

    def threads(self, T):
        """Seconds of one iteration, one process with T threads: (total, the parts)."""
        sample = self.sample * math.ceil(self.copies / T) / self.copies
        policy = self.policy * ((1 - self.p) + self.p * math.ceil(CHUNKS / T) / CHUNKS)
        fits = longest_first(self.fit_tasks(), T)
        serial = self.advantages + self.other
        return sample + policy + fits + serial, {"sampling": sample, "policy": policy, "fits": fits, "serial": serial}

    def traffic(self, line_search_candidates=1):
        """(calls, bytes) of one iteration's allreduces per rank (docs/PERFORMANCE.md's table)."""
        m, d = self.m, 8
        items = [
            (2, None),  # normaliser: obs + 1 and obs doubles: small, counted as calls only
            (1, 3 + 3 * m),
            (2 + m, 2),
            (1 + m, self.P),
            (self.cg * (1 + m), self.P),
            (1 + m, 1),
            (line_search_candidates * (2 + m), 1),
            *self.value_traffic(),
            (self.predictors * self.shaping_steps, self.Q),
            (self.predictors, 1),
            (2, 1),
        ]
        calls = sum(c for c, _ in items)
        data = sum(c * (n or 0) * d for c, n in items)
        return calls, data

    def value_traffic(self):
        """The critics' allreduces, (calls, doubles) each: with adam a gradient per minibatch and the
        loss; with trust_region (src/rl/value_function.cpp) per critic the standardisation's two
        moments, the gradient, the loss, TR_CG + 1 Hessian products and TR_LINE_SEARCH tries of
        the line search (each the loss and the KL), the loss after."""
        critics = 1 + self.m
        if self.value_fit == "adam":
            return [(critics * self.epochs * (self.batch // self.minibatch), self.V), (critics, 1)]
        return [(2 * critics, None), (critics, self.V), (critics, 1), (critics * (TR_CG + 1), self.V),
                (critics * TR_LINE_SEARCH, 2), (critics, 1)]

    def adam_steps(self):
        if self.value_fit == "trust_region":
            return 0
        return (1 + self.m) * self.epochs * (self.batch // self.minibatch)

    def ranks(self, K, alpha, beta, c_adam):
        """Seconds of one iteration at K ranks of one thread: (total, the parts)."""
        if K > self.copies:
            return math.nan, {}
        sample = self.sample * math.ceil(self.copies / K) / self.copies
        compute = (self.shaping + self.advantages + self.policy + self.value + self.other) / K
        adam = self.adam_steps() * self.V * c_adam * (1 - 1 / K)  # repeated on every rank: only the split part scales
        calls, data = self.traffic()
        comm = 0.0 if K == 1 else calls * alpha * math.ceil(math.log2(K)) + 2 * (K - 1) / K * data / beta
        return sample + compute + adam + comm, {"sampling": sample, "compute": compute + adam, "comm": comm}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="saferl bench --out FILE")
    ap.add_argument("--alpha", type=float, default=10e-6, help="seconds of latency per allreduce stage (10 us)")
    ap.add_argument("--beta", type=float, default=1.2e9, help="bytes/s per rank (1.2e9: 10 Gb/s)")
    ap.add_argument("--c-adam", type=float, default=1e-9, help="seconds per parameter of one Adam step (1 ns)")
    ap.add_argument("--cores", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32, 64])
    ap.add_argument("--copies", type=int, help="model a run with this many environment copies (config key envs; "
                    "it bounds the threads and ranks that sampling can use)")
    ap.add_argument("--check", action="store_true", help="compare the model with the CSV's two-thread row")
    a = ap.parse_args()
    with open(a.csv, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r.get("ranks") == "1"]
    one = [r for r in rows if r.get("threads") == "1"]
    if not one:
        sys.exit("scaling_model: the CSV has no row of 1 rank and 1 thread (saferl bench --threads 1 ...)")
    two = [r for r in rows if r.get("threads") == "2"]
    if a.copies is not None and a.copies < 1:
        sys.exit("scaling_model: --copies must be >= 1")
    p = None
    if two:
        # policy(2) = policy(1) (1 - p + p / 2)
        p = min(1.0, max(0.0, 2 * (1 - number(two[0], "policy_s") / number(one[0], "policy_s"))))
    base = Iteration(one[0], p, a.copies)
    copies = f"{base.copies} copies" + (f" (measured with {base.measured_copies})" if base.copies != base.measured_copies else "")
    print(f"{base.env}: batch {base.batch} over {copies}, {base.m} constraint(s), "
          f"{base.predictors} predictor(s); P = {base.P}, V = {base.V}, Q = {base.Q}; value_fit {base.value_fit}; policy update "
          f"{100 * base.p:.0f}% in the {CHUNKS} chunks{' (fitted to the 2-thread row)' if two else ' (assumed)'}")
    calls, data = base.traffic()
    print(f"per iteration and rank: {calls} allreduces, {data / 1e6:.2f} MB; alpha {a.alpha * 1e6:g} us, "
          f"beta {a.beta / 1e9:g} GB/s, Adam {a.c_adam * 1e9:g} ns/parameter")
    t1 = base.measured_total()
    print()
    print("| cores | threads, 1 process: s/iteration | speed-up | sampling / policy / fits / serial (s) |"
          " ranks x 1 thread: s/iteration | speed-up | of it, communication (s) |")
    print("|---:|---:|---:|---|---:|---:|---:|")
    for n in a.cores:
        tt, tp = base.threads(n)
        rt, rp = base.ranks(n, a.alpha, a.beta, a.c_adam)
        parts = " / ".join(f"{tp[k]:.3f}" for k in ("sampling", "policy", "fits", "serial"))
        ranks = (f"{rt:.3f} | {t1 / rt:.2f}x | {rp['comm']:.3f}" if not math.isnan(rt)
                 else f"- | - | fewer copies ({base.copies}) than ranks")
        print(f"| {n} | {tt:.3f} | {t1 / tt:.2f}x | {parts} | {ranks} |")
    if a.check:
        if not two:
            sys.exit("scaling_model: --check needs a 2-thread row in the CSV")
        measured = number(two[0], "iteration_s")
        model, _ = base.threads(2)
        print(f"\ncheck: 2 threads measured {measured:.3f} s, modelled {model:.3f} s "
              f"({100 * (model / measured - 1):+.1f}%)")


if __name__ == "__main__":
    main()
