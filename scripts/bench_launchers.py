#!/usr/bin/env python3
"""The Ray launcher's cost per run, against the local launcher on the same cores.

Starts a Ray cluster on this machine (a head with no CPUs and one worker node with --cpus CPUs, on
127.0.0.2), then runs one experiment file's grid on each launcher in interleaved rounds (local
--jobs CPUS, then Ray, then local, ...), each round into a new directory, and prints the median
wall time of each and their difference per run. Short runs (the default --set keys) make the
launcher's share visible. Stops the cluster (ray stop --force: every Ray process of this machine)
at the end. Needs Ray in this Python (pip install 'saferl[ray]').

  build/pyenv/bin/python scripts/bench_launchers.py experiments/navigation-point-tasks.yaml --seeds 2
"""

import argparse
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("file")
    parser.add_argument("--seeds", type=int, default=2)
    parser.add_argument("--cpus", type=int, default=2)
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--set", action="append", default=None, help="key=value for every run "
                        "(default: iterations=2, batch_size=2000)")
    parser.add_argument("--cli", default=os.path.join(ROOT, "build", "saferl"))
    options = parser.parse_args()
    sets = options.set or ["iterations=2", "batch_size=2000"]
    ray = os.path.join(os.path.dirname(sys.executable), "ray")
    work = tempfile.mkdtemp(prefix="saferl-launchers-")
    token = os.path.join(work, "token")
    with open(token, "w") as f:
        f.write(os.urandom(32).hex())
    env = dict(os.environ, RAY_AUTH_TOKEN_PATH=token, RAY_USAGE_STATS_ENABLED="0", SAFERL_PYTHON=sys.executable)
    port = "6391"
    address = "127.0.0.2:" + port
    common = ["--node-ip-address", "127.0.0.2", "--object-store-memory", "80000000", "--disable-usage-stats"]
    subprocess.run([ray, "start", "--head", "--port", port, "--num-cpus", "0", "--include-dashboard", "false", *common],
                   env=env, check=True, capture_output=True)
    subprocess.run([ray, "start", "--address", address, "--num-cpus", str(options.cpus), *common], env=env, check=True,
                   capture_output=True)
    time.sleep(3)
    times = {"local": [], "ray": []}
    runs = None
    try:
        for r in range(options.rounds):
            for launcher in ("local", "ray"):
                out = os.path.join(work, "%s-%d" % (launcher, r))
                args = [options.cli, "sweep", os.path.abspath(options.file), "--seeds", str(options.seeds), "--out", out,
                        "--launcher", launcher, "--status-every", "0"]
                args += ["--jobs", str(options.cpus)] if launcher == "local" else ["--address", address]
                for s in sets:
                    args += ["--set", s]
                start = time.monotonic()
                done = subprocess.run(args, env=env, capture_output=True, text=True)
                seconds = time.monotonic() - start
                if done.returncode != 0:
                    sys.exit("%s sweep failed:\n%s%s" % (launcher, done.stdout, done.stderr))
                runs = int(re.match(r"\S+: (\d+) run\(s\) to do", done.stdout).group(1))
                times[launcher].append(seconds)
                print("round %d  %-5s  %6.1f s  (%d runs)" % (r + 1, launcher, seconds, runs), flush=True)
                shutil.rmtree(out, ignore_errors=True)
    finally:
        subprocess.run([ray, "stop", "--force"], env=env, capture_output=True)
        shutil.rmtree(work, ignore_errors=True)
    local, on_ray = statistics.median(times["local"]), statistics.median(times["ray"])
    print("median of %d rounds, %d runs on %d CPUs: local %.1f s, Ray %.1f s: %+.2f s a run (%+.0f%%)"
          % (options.rounds, runs, options.cpus, local, on_ray, (on_ray - local) / runs * options.cpus,
             100 * (on_ray - local) / local))


if __name__ == "__main__":
    main()
