"""One training across two hosts: mpirun with ranks in two network namespaces of this machine.

The hosts are namespaces srA (10.213.0.1) and srB (10.213.0.2) joined by a veth pair, each with a
hostname of its own (a UTS namespace), so that Open MPI sees two nodes and its ranks talk over
TCP between them. mpirun starts in srA and reaches srB through its rsh agent, a script that runs
the command in srB (in place of ssh). Checked: 2 ranks (one a host) and 4 ranks (two a host) equal
one process up to rounding; a rank killed (SIGKILL) mid-iteration ends every rank, with Open MPI
naming the rank, the last checkpoint stays intact, and --resume across the hosts continues
exactly (the same policy hashes as the same run uninterrupted). Needs root, iproute2, util-linux's
unshare and the CLI built with MPI; skipped otherwise, unless SAFERL_REQUIRE_NETNS=1 (scripts/
cluster_test.sh, run by test.sh --full). Each step is printed (pytest -s shows the transcript).
"""

import csv
import math
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import saferl

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("SAFERL_CLI", os.path.join(ROOT, "build", "saferl"))
HOSTS = {"srA": "10.213.0.1", "srB": "10.213.0.2"}
SUBNET = "10.213.0.0/24"


def usable():
    if os.geteuid() != 0 or not shutil.which("ip") or not shutil.which("unshare") or not shutil.which("mpirun"):
        return "needs root, ip, unshare and mpirun"
    if not os.access(CLI, os.X_OK):
        return "needs the CLI at " + CLI
    if "libmpi" not in subprocess.run(["ldd", CLI], capture_output=True, text=True).stdout:
        return "the CLI is built without MPI"
    return None


if os.environ.get("SAFERL_REQUIRE_NETNS") == "1":
    assert usable() is None, usable()
pytestmark = pytest.mark.skipif(usable() is not None, reason=str(usable()) + " (bash scripts/test.sh --full runs these)")


def log(*args):
    print("[%s]" % time.strftime("%H:%M:%S"), *args, flush=True)


def sh(*args, **kwargs):
    return subprocess.run(args, check=True, capture_output=True, text=True, **kwargs)


@pytest.fixture(scope="module")
def hosts(tmp_path_factory):
    """The two namespaces, their link, their /etc/hosts, and the rsh agent; removed at the end."""
    directory = tmp_path_factory.mktemp("hosts")
    for name in HOSTS:
        subprocess.run(["ip", "netns", "del", name], capture_output=True)
    for name in HOSTS:
        sh("ip", "netns", "add", name)
        os.makedirs("/etc/netns/" + name, exist_ok=True)
        with open("/etc/netns/%s/hosts" % name, "w") as f:
            f.write("127.0.0.1 localhost\n" + "".join("%s %s\n" % (a, n) for n, a in HOSTS.items()))
    sh("ip", "link", "add", "vsrA", "type", "veth", "peer", "name", "vsrB")
    for name, address in HOSTS.items():
        device = "v" + name
        sh("ip", "link", "set", device, "netns", name)
        sh("ip", "-n", name, "addr", "add", address + "/24", "dev", device)
        sh("ip", "-n", name, "link", "set", device, "up")
        sh("ip", "-n", name, "link", "set", "lo", "up")
    agent = directory / "rsh"
    agent.write_text("#!/bin/sh\n# Open MPI's rsh agent here: `rsh HOST COMMAND...` runs COMMAND on host HOST (a namespace)\n"
                     'host=$1; shift\nexec ip netns exec "$host" unshare --uts sh -c "hostname $host; $*"\n')
    agent.chmod(0o755)
    log("hosts srA (%s) and srB (%s), joined by a veth pair" % (HOSTS["srA"], HOSTS["srB"]))
    yield agent
    for name in HOSTS:
        subprocess.run(["ip", "netns", "del", name], capture_output=True)
        shutil.rmtree("/etc/netns/" + name, ignore_errors=True)


def mpirun(agent, workdir, ranks, *args, background=False):
    """saferl with `ranks` ranks dealt to srA and srB in turn, mpirun itself on srA."""
    hostfile = workdir / "hostfile"
    hostfile.write_text("srA slots=%d\nsrB slots=%d\n" % ((ranks + 1) // 2, ranks // 2))
    command = ("hostname srA; exec mpirun --hostfile %s -np %d --map-by node --mca plm_rsh_agent %s "
               "--mca btl tcp,self --mca btl_tcp_if_include %s --mca oob_tcp_if_include %s %s %s"
               % (hostfile, ranks, agent, SUBNET, SUBNET, CLI, " ".join(args)))
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    argv = ["ip", "netns", "exec", "srA", "unshare", "--uts", "sh", "-c", command]
    if background:
        return subprocess.Popen(argv, cwd=workdir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    out = subprocess.run(argv, cwd=workdir, env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    return out.stdout


def rows(run_dir):
    with open(os.path.join(run_dir, "progress.csv"), newline="") as f:
        return list(csv.DictReader(f))


TRAIN = ["train", "--env", "PointCircle", "--batch-size", "4001", "--threads", "1", "--quiet", "--set", "envs=4"]


def test_two_and_four_ranks_on_two_hosts_equal_one_process(hosts, tmp_path):
    sh(CLI, *TRAIN, "--iterations", "3", "--out", str(tmp_path / "single"))
    single = saferl.load(str(tmp_path / "single"))
    obs = np.random.default_rng(0).normal(size=(200, saferl.make("PointCircle").observation_space.shape[0]))
    for ranks in (2, 4):
        out = mpirun(hosts, tmp_path, ranks, *TRAIN, "--iterations", "3", "--out", "np%d" % ranks)
        log("%d ranks on srA and srB:" % ranks, out.strip().splitlines()[0] if out.strip() else "")
        got = rows(tmp_path / ("np%d" % ranks))
        want = rows(tmp_path / "single")
        assert len(got) == len(want) == 3
        worst = 0.0
        for g, w in zip(got, want):
            for key in w:
                if key.startswith("time_") or key in ("steps_per_second", "policy_hash") or not w[key]:
                    continue
                a, b = float(g[key]), float(w[key])
                worst = max(worst, abs(a - b) / max(1.0, abs(b)))
        distributed = saferl.load(str(tmp_path / ("np%d" % ranks)))
        gap = np.max(np.abs(distributed.act(obs) - single.act(obs)))
        log("%d ranks against one process: progress columns within %.1e, actions within %.1e" % (ranks, worst, gap))
        assert worst < 1e-6 and gap < 1e-8


def saferl_ranks(host):
    pids = sh("ip", "netns", "pids", host).stdout.split()
    found = []
    for pid in pids:
        try:
            with open("/proc/%s/comm" % pid) as f:
                if f.read().strip() == "saferl":
                    found.append(int(pid))
        except OSError:
            pass
    return found


def test_a_rank_killed_mid_iteration_ends_every_rank_and_resume_continues_exactly(hosts, tmp_path):
    # an iteration lasts a few seconds here, most of it the value fits' allreduces over TCP
    long_run = TRAIN + ["--iterations", "6", "--set", "checkpoint_every=1"]
    straight = mpirun(hosts, tmp_path, 2, *long_run, "--out", "straight")
    log("the same run uninterrupted on 2 ranks:", straight.strip().splitlines()[-1] if straight.strip() else "")
    job = mpirun(hosts, tmp_path, 2, *long_run, "--out", "killed", background=True)
    progress = tmp_path / "killed" / "progress.csv"
    deadline = time.monotonic() + 300
    while not (progress.exists() and len(progress.read_text().splitlines()) >= 4):  # header and 3 rows
        assert job.poll() is None and time.monotonic() < deadline, job.stdout.read() if job.poll() is not None else "slow"
        time.sleep(0.05)
    done = len(progress.read_text().splitlines()) - 1
    victims = saferl_ranks("srB")
    assert len(victims) == 1, victims
    os.kill(victims[0], signal.SIGKILL)
    log("killed rank 1 on srB (SIGKILL, pid %d) in its iteration %d" % (victims[0], done + 1))
    output, _ = job.communicate(timeout=120)
    log("mpirun exit status %d; it said:" % job.returncode)
    for line in output.strip().splitlines()[-12:]:
        log("   ", line)
    assert job.returncode != 0
    assert "exited on signal 9" in output and "srB" in output, output
    assert saferl_ranks("srA") == [] and saferl_ranks("srB") == [], "a rank outlived the job"
    # the checkpoint is one of the finished iterations, whole; progress rows after it are dropped
    resumed = mpirun(hosts, tmp_path, 2, "train", "--resume", "killed", "--iterations", "6", "--quiet")
    log("resumed on 2 ranks:", resumed.strip().splitlines()[0] if resumed.strip() else "")
    got, want = rows(tmp_path / "killed"), rows(tmp_path / "straight")
    assert [r["iteration"] for r in got] == [str(i) for i in range(1, 7)]
    assert [r["policy_hash"] for r in got] == [r["policy_hash"] for r in want]
    log("the resumed run's policy hashes equal the uninterrupted run's, all 6 iterations")
    assert math.isfinite(float(got[-1]["episode_return"]))
