"""scripts/scaling_model.py: the iteration at T threads and K ranks from a bench CSV, checked by hand
on a synthetic row, and on a CSV that this build's `saferl bench --out` wrote."""

import csv
import importlib.util
import math
import os
import subprocess
import sys

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.path.join(ROOT, "build", "saferl")
SCRIPT = os.path.join(ROOT, "scripts", "scaling_model.py")

spec = importlib.util.spec_from_file_location("scaling_model", SCRIPT)
model = importlib.util.module_from_spec(spec)
spec.loader.exec_module(model)

ROW = {
    "env": "Synthetic", "batch": "1000", "copies": "10", "constraints": "1", "predictors": "1",
    "policy_parameters": "100", "value_parameters": "50", "predictor_parameters": "20",
    "value_minibatch": "100", "value_epochs": "2", "cg_iterations": "3", "shaping_steps": "4",
    "sample_s": "10", "shaping_s": "1", "advantages_s": "0.5", "policy_s": "8", "value_s": "4",
    "update_s": "14",  # 0.5 s more than the named parts: serial
}


def test_one_thread_is_the_measurement():
    it = model.Iteration(ROW, 0.5)
    assert it.measured_total() == pytest.approx(24.0)
    assert it.threads(1)[0] == pytest.approx(24.0)
    assert it.ranks(1, 1e-5, 1e9, 1e-9)[0] == pytest.approx(24.0)


def test_threads_by_hand():
    it = model.Iteration(ROW, 0.5)
    # 3 threads: copies ceil(10/3) = 4 of 10; policy 0.5 serial + 0.5 * ceil(8/3)/8 = 3/8;
    # fits: tasks 2, 2 (value) and 1 (predictor) on 3 threads: 2; serial 0.5 + 0.5
    total, parts = it.threads(3)
    assert parts["sampling"] == pytest.approx(4.0)
    assert parts["policy"] == pytest.approx(8 * (0.5 + 0.5 * 3 / 8))
    assert parts["fits"] == pytest.approx(2.0)
    assert total == pytest.approx(4.0 + 5.5 + 2.0 + 1.0)
    # two threads: the fits' longest-first schedule puts 2 | 2 + 1
    assert it.threads(2)[1]["fits"] == pytest.approx(3.0)
    # past the copies and the chunks nothing more is split
    assert it.threads(64)[0] == pytest.approx(it.threads(10)[0])


def test_the_trust_region_fit_by_hand():
    adam = model.Iteration(ROW, 0.5)
    tr = model.Iteration(dict(ROW, value_fit="trust_region"), 0.5)
    (adam_calls, adam_data), (tr_calls, tr_data) = adam.traffic(), tr.traffic()
    # adam: 2 critics x 2 epochs x 10 minibatches of 50 doubles, and 2 losses; trust_region, per
    # critic: 2 moments (calls only), the gradient (50), the loss, 11 Hessian products (50), one
    # line-search try (2 doubles), the loss after
    assert adam_calls - tr_calls == (40 + 2) - 2 * (2 + 1 + 1 + 11 + 1 + 1)
    assert adam_data - tr_data == 8 * ((40 * 50 + 2) - 2 * (50 + 1 + 11 * 50 + 2 + 1))
    # no Adam step repeated on every rank
    alpha, beta, c_adam = 1e-3, 1e6, 1e-6
    assert tr.ranks(4, alpha, beta, 0)[0] == pytest.approx(tr.ranks(4, alpha, beta, c_adam)[0])
    assert adam.ranks(4, alpha, beta, 0)[0] < adam.ranks(4, alpha, beta, c_adam)[0]
    with pytest.raises(SystemExit, match="neither adam nor trust_region"):
        model.Iteration(dict(ROW, value_fit="sgd"), 0.5)


def test_traffic_and_ranks_by_hand():
    it = model.Iteration(ROW, 0.5)
    calls, data = it.traffic()
    # normaliser 2, statistics 1, advantage normalisation 3, gradients 2, CG 3 * 2, surrogates 2,
    # one line-search candidate 3, value minibatches 2 * 2 * 10 (+ 2 losses), predictor 4 (+ 1), hash 2
    assert calls == 2 + 1 + 3 + 2 + 6 + 2 + 3 + 40 + 2 + 4 + 1 + 2
    doubles = 6 + 3 * 2 + 2 * 100 + 6 * 100 + 2 + 3 + 40 * 50 + 2 + 4 * 20 + 1 + 2
    assert data == 8 * doubles
    alpha, beta, c_adam = 1e-3, 1e6, 1e-6
    total, parts = it.ranks(4, alpha, beta, c_adam)
    comm = calls * alpha * 2 + 2 * 3 / 4 * data / beta
    assert parts["comm"] == pytest.approx(comm)
    assert parts["sampling"] == pytest.approx(10 * 3 / 10)
    compute = (1 + 0.5 + 8 + 4 + 0.5) / 4 + 40 * 50 * c_adam * 3 / 4
    assert total == pytest.approx(3.0 + compute + comm)
    assert math.isnan(it.ranks(11, alpha, beta, c_adam)[0])  # more ranks than copies: refused


def test_on_a_bench_csv_of_this_build(tmp_path):
    assert os.access(CLI, os.X_OK), f"{CLI}: build saferl first (scripts/build.sh)"
    out = tmp_path / "bench.csv"
    subprocess.run([CLI, "bench", "--env", "PointCircle", "--threads", "1", "2", "--seconds", "0.05",
                    "--iterations", "1", "--batch-size", "2000", "--out", str(out)],
                   check=True, capture_output=True, text=True)
    rows = list(csv.DictReader(out.open()))
    assert [r["threads"] for r in rows] == ["1", "2"]
    one = model.Iteration(rows[0])
    assert (one.copies, one.m, one.predictors) == (8, 1, 1)  # PointCircle's defaults: 8 copies, shaping on
    assert one.P > 0 and one.V > 0 and one.Q > 0 and one.minibatch > 0 and one.epochs > 0
    assert one.threads(1)[0] == pytest.approx(float(rows[0]["iteration_s"]), rel=1e-6)  # the CSV has 10 digits
    done = subprocess.run([sys.executable, SCRIPT, str(out), "--check", "--copies", "16"],
                          check=True, capture_output=True, text=True).stdout
    assert "16 copies (measured with 8)" in done and "check: 2 threads measured" in done
    assert done.count("\n| ") == 1 + 7  # the header, then 1..64 cores
    bad = subprocess.run([sys.executable, SCRIPT, str(out), "--copies", "0"], capture_output=True, text=True)
    assert bad.returncode != 0 and "--copies must be >= 1" in bad.stderr
