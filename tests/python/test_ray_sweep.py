"""saferl sweep --launcher ray on a Ray cluster of a head and two worker nodes on this machine.

A worker node killed (SIGKILL, all its processes and the trainings on it) while its run is in the
middle of an iteration: the sweep finishes, each run's progress.csv holds each iteration once,
and every run equals the same run of a local sweep bit for bit. The head killed mid-sweep: the
sweep ends saying so, and after a new cluster is started the same command completes it, equal to
the local sweep too. Needs Ray (scripts/test.sh --full installs it; without it these skip, unless
SAFERL_REQUIRE_RAY=1) and the CLI (SAFERL_CLI, default build/saferl). Each step is printed
(pytest -s shows the transcript).
"""

import csv
import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest

try:
    import ray  # noqa: F401

    HAVE_RAY = True
except ImportError:
    HAVE_RAY = False

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.environ.get("SAFERL_CLI", os.path.join(ROOT, "build", "saferl"))
RAY = os.path.join(os.path.dirname(sys.executable), "ray")

if os.environ.get("SAFERL_REQUIRE_RAY") == "1":
    assert HAVE_RAY, "SAFERL_REQUIRE_RAY=1 but Ray is not installed for " + sys.executable
    assert os.access(CLI, os.X_OK), "SAFERL_REQUIRE_RAY=1 but there is no saferl CLI at " + CLI
pytestmark = pytest.mark.skipif(not HAVE_RAY or not os.access(CLI, os.X_OK),
                                reason="needs Ray and the CLI (bash scripts/test.sh --full runs these)")

# 4 runs x 16 iterations, a checkpoint each; an iteration lasts about half a second here (16: on a
# loaded machine Ray's cancel reached the trainings 6 s after Ctrl-C, when 10 were all done)
ITERATIONS = 16
EXPERIMENT = """name: lossless
env: PointCircle
iterations: %d
set: {batch_size: 30000, checkpoint_every: 1}
runs:
  cpo: {algo: cpo}
  trpo: {algo: trpo}
""" % ITERATIONS
RUNS = ["cpo-seed0", "cpo-seed1", "trpo-seed0", "trpo-seed1"]
TIMING = re.compile(r"^time_|steps_per_second")


def log(*args):
    print("[%s]" % time.strftime("%H:%M:%S"), *args, flush=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.2", 0))
        return s.getsockname()[1]


class Cluster:
    """A head with no CPUs (the driver's node) and worker nodes of one CPU each, all on 127.0.0.2:
    Ray takes 127.0.0.1 for a name of the machine and uses its network address instead, and the
    rest of 127/8 is loopback too."""

    def __init__(self, directory, port=None):
        self.port = port or free_port()
        self.address = "127.0.0.2:%d" % self.port
        token = os.path.join(directory, "ray-token")
        if not os.path.exists(token):
            with open(token, "w") as f:
                f.write(os.urandom(32).hex())
        # a lost node is noticed in seconds, a lost head too
        self.env = dict(os.environ, RAY_AUTH_TOKEN_PATH=token, RAY_USAGE_STATS_ENABLED="0",
                        RAY_health_check_period_ms="1000", RAY_health_check_timeout_ms="1000",
                        RAY_health_check_failure_threshold="3", RAY_gcs_rpc_server_reconnect_timeout_s="5",
                        SAFERL_PYTHON=sys.executable)
        common = ["--node-ip-address", "127.0.0.2", "--object-store-memory", "80000000", "--disable-usage-stats"]
        self.ray("start", "--head", "--port", str(self.port), "--num-cpus", "0", "--include-dashboard", "false", *common)
        for _ in range(2):
            self.ray("start", "--address", self.address, "--num-cpus", "1", *common)
        self.wait_for_nodes(3)

    def ray(self, *args):
        subprocess.run([RAY, *args], env=self.env, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       start_new_session=True, timeout=120)

    def wait_for_nodes(self, count):
        probe = ("import ray; ray.init(address=%r, logging_level='ERROR'); "
                 "print(sum(1 for n in ray.nodes() if n['Alive']))" % self.address)
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            out = subprocess.run([sys.executable, "-c", probe], env=self.env, capture_output=True, text=True)
            if out.stdout.strip() == str(count):
                return
            time.sleep(1)
        raise AssertionError("the Ray cluster did not reach %d nodes" % count)

    def stop(self):
        subprocess.run([RAY, "stop", "--force"], env=self.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def processes():
    """pid: (parent pid, command line) of every process."""
    table = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            with open("/proc/%s/cmdline" % entry, "rb") as f:
                cmdline = f.read().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        table[int(entry)] = (ppid, cmdline)
    return table


def session_of(pid):
    try:
        return os.getsid(pid)
    except OSError:
        return None


def kill_node(member):
    """SIGKILL to every process of the node that `member` belongs to (a node is the session its
    `ray start` made), and to every process below them (the trainings, in sessions of their own):
    the node lost as a machine is. Returns their command lines."""
    table = processes()
    session = session_of(member)
    doomed = {p for p in table if session_of(p) == session}
    frontier = list(doomed)
    while frontier:
        parent = frontier.pop()
        for pid, (ppid, _) in table.items():
            if ppid == parent and pid not in doomed:
                doomed.add(pid)
                frontier.append(pid)
    for pid in doomed:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    return sorted(table[p][1][:100].strip() for p in doomed)


def raylet_of(node_prefix):
    for pid, (_, cmdline) in processes().items():
        if "/raylet/raylet " in cmdline and "--node_id=" + node_prefix in cmdline:
            return pid
    raise AssertionError("no raylet for node " + node_prefix)


def gcs_server(port):
    for pid, (_, cmdline) in processes().items():
        if "/gcs/gcs_server " in cmdline and "--gcs_server_port=%d " % port in cmdline + " ":
            return pid
    raise AssertionError("no GCS server on port %d" % port)


def rows(run_dir):
    path = os.path.join(run_dir, "progress.csv")
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class Sweep:
    """saferl sweep in the background, its lines collected as they come."""

    def __init__(self, cwd, env, *args):
        self.lines = []
        self.process = subprocess.Popen([CLI, "sweep", "exp.yaml", "--seeds", "2", "--out", "runs", "--status-every", "0",
                                         *args], cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                        text=True)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.process.stdout:
            log("sweep:", line.rstrip())
            self.lines.append(line.rstrip())

    def wait(self, timeout=600):
        rc = self.process.wait(timeout=timeout)
        self.reader.join(10)
        return rc


@pytest.fixture(scope="module")
def local_runs(tmp_path_factory):
    """The same sweep on the local launcher, the runs to compare with."""
    directory = tmp_path_factory.mktemp("local")
    (directory / "exp.yaml").write_text(EXPERIMENT)
    out = subprocess.run([CLI, "sweep", "exp.yaml", "--seeds", "2", "--out", "runs", "--jobs", "2"], cwd=directory,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    return directory / "runs" / "lossless"


def assert_equal_runs(ray_runs, local_runs):
    for run in RUNS:
        got, want = rows(ray_runs / run), rows(local_runs / run)
        assert [r["iteration"] for r in got] == [str(i) for i in range(1, ITERATIONS + 1)], run + ": each iteration once"
        strip = [{k: v for k, v in r.items() if not TIMING.search(k)} for r in got]
        assert strip == [{k: v for k, v in r.items() if not TIMING.search(k)} for r in want], run + ": progress.csv"
        assert (ray_runs / run / "checkpoint.bin").read_bytes() == (local_runs / run / "checkpoint.bin").read_bytes(), \
            run + ": checkpoint.bin"
    log("every run equals the local sweep's: progress.csv (less its timings) and checkpoint.bin, byte for byte")


def wait_for_mid_run(sweep, runs_dir, rows_at_least=2, timeout=300):
    """A run started on a worker node with rows_at_least iterations written and more to do: the
    moment just after its iteration's row was written (the next one has begun)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for line in list(sweep.lines):
            m = re.match(r"\s+(?:re)?started runs/lossless/(\S+) on 127\.0\.0\.2 \(node ([0-9a-f]{8})\)", line)
            if not m:
                continue
            done = len(rows(runs_dir / m.group(1)))
            if rows_at_least <= done < ITERATIONS - 2:
                while len(rows(runs_dir / m.group(1))) == done:
                    time.sleep(0.02)
                return m.group(1), m.group(2), done + 1
        assert sweep.process.poll() is None, "the sweep ended before a run was half done"
        time.sleep(0.05)
    raise AssertionError("no run reached iteration %d" % rows_at_least)


@pytest.fixture
def workdir(tmp_path):
    directory = tmp_path / "ray"
    directory.mkdir()
    (directory / "exp.yaml").write_text(EXPERIMENT)
    yield directory
    subprocess.run([RAY, "stop", "--force"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def sweep_on_a_new_cluster(workdir):
    """A new cluster, the sweep started on it, and the moment one of its runs is mid-way."""
    cluster = Cluster(str(workdir))
    log("cluster up at", cluster.address, "(a head with 0 CPUs, 2 worker nodes with 1 CPU each)")
    sweep = Sweep(workdir, cluster.env, "--launcher", "ray", "--address", cluster.address)
    runs_dir = workdir / "runs" / "lossless"
    return cluster, sweep, runs_dir, wait_for_mid_run(sweep, runs_dir)


def test_a_lost_worker_node_loses_nothing(local_runs, workdir):
    cluster, sweep, runs_dir, (run, node, iteration) = sweep_on_a_new_cluster(workdir)
    killed = kill_node(raylet_of(node))
    log("killed node %s (SIGKILL) with %s in its iteration %d: %d processes:" % (node, run, iteration, len(killed)))
    for c in killed:
        log("   ", c)
    rc = sweep.wait()
    assert rc == 0, "\n".join(sweep.lines)
    assert any(re.match(r"\s+restarted runs/lossless/%s on " % run, line) for line in sweep.lines), \
        "the lost run was not started again:\n" + "\n".join(sweep.lines)
    assert sum(1 for line in sweep.lines if line.strip().startswith("finished ")) == 4
    assert_equal_runs(runs_dir, local_runs)


def test_a_lost_head_then_the_same_command_completes_the_sweep(local_runs, workdir):
    cluster, sweep, runs_dir, (run, _, iteration) = sweep_on_a_new_cluster(workdir)
    killed = kill_node(gcs_server(cluster.port))
    log("killed the head (SIGKILL) with %s in its iteration %d: %d processes:" % (run, iteration, len(killed)))
    for c in killed:
        log("   ", c)
    rc = sweep.wait()
    assert rc != 0, "the sweep did not notice its lost head:\n" + "\n".join(sweep.lines)
    assert any("lost its Ray cluster" in line and "run the same sweep again" in line for line in sweep.lines), \
        "\n".join(sweep.lines)
    cluster.stop()  # what is left of the old cluster's worker nodes
    log("the old cluster stopped; a new head and 2 worker nodes on the same port")
    cluster = Cluster(str(workdir), cluster.port)
    again = Sweep(workdir, cluster.env, "--launcher", "ray", "--address", cluster.address)
    assert again.wait() == 0, "\n".join(again.lines)
    assert not any(line.strip().startswith("FAILED") for line in again.lines)
    # (the trainings running when the head went carry on to the end of their run or stop with a
    # checkpoint when their node gives up on the head; the rest are started by the second command)
    todo = re.match(r"lossless: (\d+) run\(s\) to do, (\d+) already finished", again.lines[0])
    assert todo and int(todo.group(1)) >= 1 and int(todo.group(1)) + int(todo.group(2)) == 4, again.lines[0]
    assert_equal_runs(runs_dir, local_runs)


def test_ctrl_c_stops_every_training_with_a_checkpoint_and_the_same_command_resumes(local_runs, workdir):
    cluster, sweep, runs_dir, (run, _, iteration) = sweep_on_a_new_cluster(workdir)
    sweep.process.send_signal(signal.SIGINT)
    log("SIGINT to the sweep with %s in its iteration %d" % (run, iteration))
    assert sweep.wait() == 128 + signal.SIGINT, "\n".join(sweep.lines)
    assert any("stopping 2 running training(s), each with a checkpoint" in line for line in sweep.lines)
    stopped = [re.match(r"\s+stopped runs/lossless/\S+ at iteration (\d+)$", line) for line in sweep.lines]
    stopped = [int(m.group(1)) for m in stopped if m]
    assert len(stopped) == 2, "\n".join(sweep.lines)
    # a run may still have reached its end before Ray's cancel reached it (6 s after Ctrl-C on a
    # loaded machine): the same command then counts it finished
    ended = sum(1 for iteration in stopped if iteration >= ITERATIONS)
    assert not [p for p, (_, c) in processes().items() if c.startswith(CLI + " train")], "a training outlived the sweep"
    # the rest from Python, on the same cluster
    script = ("import saferl; saferl.sweep('exp.yaml', seeds=2, out='runs', launcher='ray', address=%r, cli=%r)"
              % (cluster.address, CLI))
    again = subprocess.run([sys.executable, "-c", script], cwd=workdir, env=cluster.env, capture_output=True, text=True,
                           timeout=600)
    log("saferl.sweep(..., launcher='ray'):", again.stdout)
    assert again.returncode == 0, again.stdout + again.stderr
    assert re.search(r"lossless: %d run\(s\) to do, %d already finished, on the Ray cluster at 127\.0\.0\.2:\d+ "
                     r"\(2 CPUs on 3 nodes\)" % (4 - ended, ended), again.stdout), again.stdout
    assert_equal_runs(runs_dir, local_runs)


def test_without_a_cluster_the_sweep_says_so(workdir):
    env = dict(os.environ, RAY_ADDRESS="", SAFERL_PYTHON=sys.executable)
    out = subprocess.run([CLI, "sweep", "exp.yaml", "--seeds", "1", "--out", "runs", "--launcher", "ray", "--address",
                          "127.0.0.2:%d" % free_port()], cwd=workdir, env=env, capture_output=True, text=True, timeout=300)
    assert out.returncode != 0
    assert "--launcher ray: cannot reach the Ray cluster at 127.0.0.2:" in out.stderr, out.stdout + out.stderr
    # nothing was started, and nothing but the driver's log written
    assert sorted(os.listdir(workdir / "runs" / "lossless")) == ["ray-driver.log"]


def test_a_run_that_cannot_start_is_named_and_the_others_go_on(workdir):
    cluster = Cluster(str(workdir))
    (workdir / "runs" / "lossless" / "cpo-seed0.log").mkdir(parents=True)  # its log cannot be opened
    sweep = Sweep(workdir, cluster.env, "--launcher", "ray", "--address", cluster.address)
    assert sweep.wait() == 1, "\n".join(sweep.lines)
    failed = [line for line in sweep.lines if line.strip().startswith("FAILED")]
    assert len(failed) == 1 and failed[0].startswith("  FAILED runs/lossless/cpo-seed0 (IsADirectoryError: "), failed
    assert sum(1 for line in sweep.lines if line.strip().startswith("finished ")) == 3, "\n".join(sweep.lines)


def test_runs_that_no_node_can_hold_are_named_and_ctrl_c_stops_them_queued(workdir):
    cluster = Cluster(str(workdir))
    sweep = Sweep(workdir, cluster.env, "--launcher", "ray", "--address", cluster.address, "--set", "threads=2")
    deadline = time.monotonic() + 120
    while sum(1 for line in sweep.lines if "asks for 2 CPUs" in line) < 4:
        assert time.monotonic() < deadline and sweep.process.poll() is None, "\n".join(sweep.lines)
        time.sleep(0.1)
    sweep.process.send_signal(signal.SIGINT)
    assert sweep.wait() == 128 + signal.SIGINT, "\n".join(sweep.lines)
    assert "  runs/lossless/cpo-seed0: asks for 2 CPUs (its threads) and no node has more than 1: it waits for such " \
           "a node to join (or stop the sweep and set threads=1)" in sweep.lines, "\n".join(sweep.lines)
    assert any("stopping 0 running training(s)" in line for line in sweep.lines), "\n".join(sweep.lines)
    assert not any(line.strip().startswith(("started", "stopped", "FAILED")) for line in sweep.lines)
    assert sorted(os.listdir(workdir / "runs" / "lossless")) == ["ray-driver.log"]
