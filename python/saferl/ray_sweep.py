"""The Ray side of ``saferl sweep --launcher ray``: each training of a sweep as a Ray task.

``saferl sweep`` plans the sweep (which runs to start or resume, the settings check) and shows
it; it starts this driver (``python -m saferl.ray_sweep [--address HOST:PORT]``) and talks to it
a line at a time. In: a JSON object per job (its run directory, log, working directory, the saferl
executable, its CPUs, the arguments that start it and those that resume it), and ``stop``. Out:
``ready``, ``started``, ``note``, ``finished``, ``failed``, ``stopped`` and ``error`` lines,
tab-separated (apps/saferl/sweep_command.cpp reads them).

A task asks for as many CPUs as its run has threads and runs ``saferl train`` in the sweep's
working directory, which every node sees at the same path (a shared file system). It chooses when
it starts: a run directory with a checkpoint is resumed, none is started; so a task that Ray runs
again after its node was lost carries on from the last checkpoint. A lost node's training is
gone with it; one that outlived its Ray worker stops with a checkpoint (SAFERL_SWEEP_PARENT), and
the next attempt waits for it to let go of the run directory's lock.

Standard library and Ray only: run as ``__main__``, the task's code travels to the nodes with it.
"""

import argparse
import fcntl
import json
import os
import signal
import subprocess
import sys
import threading
import time

# Ray runs a task again this many times when its node or worker is lost
RETRIES = 3
# seconds a task waits for an earlier attempt's training to let go of its run directory
LOCK_WAIT_S = 900


# the sweep's channel: standard output as it was when this started; what else is written there
# (Ray's own messages) goes to standard error, the driver's log
_channel = None


def _say(*fields):
    line = "\t".join(str(f).replace("\t", " ").replace("\n", " ") for f in fields)
    _channel.write(line + "\n")
    _channel.flush()


def _wait_for_lock(run_dir):
    """Until no process holds run_dir/lock (flock, as saferl's DirectoryLock takes it)."""
    path = os.path.join(run_dir, "lock")
    deadline = time.monotonic() + LOCK_WAIT_S
    while True:
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW)
        except FileNotFoundError:
            return
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return
        except BlockingIOError:
            if time.monotonic() > deadline:
                return  # saferl train then says who holds it
        finally:
            os.close(fd)
        time.sleep(1.0)


def _train(job, events):
    """One training: started or resumed as its directory is now; returns saferl's exit status."""
    import ray

    context = ray.get_runtime_context()
    node = "%s (node %s)" % (ray.util.get_node_ip_address(), context.get_node_id()[:8])
    events.put(("started", job["job"], node))
    for path, what in ((job["cwd"], "the sweep's working directory"), (job["exe"], "the saferl executable")):
        if not os.path.exists(path):
            raise RuntimeError("%s %s is not on %s: every node must see it at the same path (a shared file system, "
                               "docs/cluster.md)" % (what, path, node))
    run_dir = os.path.join(job["cwd"], job["dir"])
    resume = os.path.exists(os.path.join(run_dir, "checkpoint.bin"))
    if resume:
        _wait_for_lock(run_dir)
    arguments = job["resume"] if resume else job["fresh"]
    environment = dict(os.environ, SAFERL_SWEEP_PARENT=str(os.getpid()))
    with open(os.path.join(job["cwd"], job["log"]), "ab") as log:
        process = subprocess.Popen(
            [job["exe"]] + arguments[1:], cwd=job["cwd"], stdin=subprocess.DEVNULL, stdout=log,
            stderr=subprocess.STDOUT, env=environment, start_new_session=True)
    try:
        # short waits: Ray's cancel (the sweep stopped) raises KeyboardInterrupt only between them
        while process.poll() is None:
            time.sleep(0.1)
        return process.returncode
    except BaseException:
        # cancelled (the sweep was stopped): the training ends its iteration with a checkpoint
        process.terminate()
        while True:
            try:
                process.wait()
                break
            except BaseException:
                continue
        raise


def _reader(jobs, stop):
    """The sweep's lines: a job each, "stop", or the end (the sweep is gone: stop too)."""
    for raw in sys.stdin.buffer:
        line = raw.decode("utf-8", "surrogateescape").strip()
        if line == "stop":
            break
        if line:
            jobs.append(json.loads(line))
    stop.set()


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m saferl.ray_sweep", description=__doc__.split("\n")[0])
    parser.add_argument("--address", default=None, help="the Ray cluster (default: RAY_ADDRESS or auto)")
    options = parser.parse_args(argv)
    global _channel
    sys.stdout.flush()
    _channel = os.fdopen(os.dup(1), "w", encoding="utf-8", errors="surrogateescape")
    os.dup2(2, 1)
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the sweep forwards Ctrl-C as "stop"
    try:
        import ray
        from ray.util.queue import Queue
        from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy
    except ImportError as error:
        _say("error", "Ray is not installed for %s (%s): pip install 'saferl[ray]'" % (sys.executable, error))
        return 1
    address = options.address or os.environ.get("RAY_ADDRESS") or "auto"
    try:
        ray.init(address=address, log_to_driver=False, logging_level="ERROR", configure_logging=False)
    except Exception as error:  # ConnectionError, or Ray's own
        _say("error", "cannot reach the Ray cluster at %s: %s" % (address, error))
        return 1
    nodes = [n for n in ray.nodes() if n.get("Alive")]
    cpus = int(ray.cluster_resources().get("CPU", 0))
    largest = max([int(n.get("Resources", {}).get("CPU", 0)) for n in nodes] or [0])
    gcs = ray.get_runtime_context().gcs_address
    _say("ready", cpus, len(nodes), gcs)
    # the tasks' "started" messages, kept on this node (a lost node loses none of them)
    here = NodeAffinitySchedulingStrategy(node_id=ray.get_runtime_context().get_node_id(), soft=False)
    events = Queue(actor_options={"num_cpus": 0, "scheduling_strategy": here})
    train = ray.remote(_train)
    jobs, stop = [], threading.Event()
    threading.Thread(target=_reader, args=(jobs, stop), daemon=True).start()
    tasks = {}  # a task's ObjectRef: its job number
    stopping = False
    try:
        while True:
            while jobs and not stopping:
                job = jobs.pop(0)
                if job["cpus"] > largest:
                    _say("note", job["job"], "asks for %d CPUs (its threads) and no node has more than %d: it waits for "
                         "such a node to join (or stop the sweep and set threads=%d)" % (job["cpus"], largest, largest))
                ref = train.options(num_cpus=job["cpus"], max_retries=RETRIES, retry_exceptions=False).remote(job, events)
                tasks[ref] = job["job"]
            if stop.is_set() and not stopping:
                stopping = True
                for ref in tasks:
                    ray.cancel(ref)
            for message in events.get_nowait_batch(events.qsize()) if events.qsize() else []:
                _say(*message)
            if not tasks:
                if stopping:
                    break
                time.sleep(0.2)
                continue
            done, _ = ray.wait(list(tasks), num_returns=1, timeout=0.2)
            for ref in done:
                job = tasks.pop(ref)
                for message in events.get_nowait_batch(events.qsize()) if events.qsize() else []:
                    _say(*message)
                try:
                    _say("finished", job, ray.get(ref))
                except (ray.exceptions.TaskCancelledError, ray.exceptions.RayTaskError) as error:
                    if stopping:
                        _say("stopped", job)
                    else:
                        cause = getattr(error, "cause", None) or error  # the task's own exception
                        _say("failed", job, "%s: %s" % (type(cause).__name__, (str(cause).splitlines() or [""])[-1]))
                except ray.exceptions.RayError as error:
                    if stopping:
                        _say("stopped", job)
                    else:
                        _say("failed", job, "lost %d times, no more tries: %s: %s"
                             % (RETRIES + 1, type(error).__name__, str(error).splitlines()[0]))
    except Exception as error:  # the cluster itself is gone (its head), or Ray failed
        _say("error", "%s: %s" % (type(error).__name__, str(error).splitlines()[0] if str(error) else ""))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
