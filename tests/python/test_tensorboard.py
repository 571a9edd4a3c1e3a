"""A run's TensorBoard events, read by TensorBoard's own reader (its event accumulator, which
checks every record's CRC): each progress.csv column as a scalar per iteration under a section
(episode/, update/, ...), the same values (as 32-bit floats), and the run's configuration as text;
a stopped and resumed run has each step once."""

import csv
import math

import numpy as np
import saferl
from tensorboard.backend.event_processing import event_accumulator


def _events(run_dir):
    acc = event_accumulator.EventAccumulator(
        str(run_dir), size_guidance={event_accumulator.SCALARS: 0, event_accumulator.TENSORS: 0})
    acc.Reload()
    return acc


def _progress(run_dir):
    with open(f"{run_dir}/progress.csv") as f:
        return list(csv.DictReader(f))


def _numeric(value):
    try:
        v = float(value)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def test_tensorboard_reads_every_progress_column(tmp_path):
    config = {"iterations": 4, "batch_size": 2000, "envs": 4, "checkpoint_every": 2}
    stop_after = {"n": 0}

    def callback(row):
        stop_after["n"] += 1
        return stop_after["n"] < 3  # stop after iteration 3 (a stop writes a checkpoint)

    run = tmp_path / "run"
    assert saferl.train(env="PointCircle", algo="cpo", config=config, out=str(run), callback=callback)["stopped"]
    saferl.resume(str(run))

    acc = _events(run)
    rows = _progress(run)
    assert len(rows) == 4
    columns = [c for c in rows[0] if c not in ("iteration", "policy_hash")]
    # each column under a section: episode/episode_return, update/kl, time/steps_per_second, ...
    by_column = {tag.split("/", 1)[1]: tag for tag in acc.Tags()["scalars"]}
    assert by_column["episode_return"] == "episode/episode_return" and by_column["kl"] == "update/kl"
    tags = set(by_column)
    assert {"episode_return", "episode_cost", "kl", "cpo_case", "steps_per_second"} <= tags
    for column in columns:
        values = [_numeric(r[column]) for r in rows]
        if all(v is None for v in values):
            assert column not in tags
            continue
        events = acc.Scalars(by_column[column])
        expected = [(int(r["iteration"]), np.float32(v)) for r, v in zip(rows, values) if v is not None]
        assert [(e.step, np.float32(e.value)) for e in events] == expected, column

    (config_event,) = acc.Tensors("config")
    text = config_event.tensor_proto.string_val[0].decode()
    assert "    env: PointCircle" in text and "    algo: cpo" in text
