"""saferl export --out policy.onnx: the file passes ONNX's own checker, and onnxruntime computes
from it the action that saferl.load(run).act(obs, deterministic=True) gives, to float32 rounding,
with the normaliser (a tanh policy trained with it) and without (a relu policy trained without)."""

import os
import subprocess

import numpy as np
import onnx
import onnxruntime
import pytest
import saferl

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.path.join(ROOT, "build", "saferl")


@pytest.mark.parametrize("activation,normalise,ops", [
    ("tanh", True, ["Sub", "Mul", "Clip", "Gemm", "Tanh", "Gemm", "Tanh", "Gemm"]),
    ("relu", False, ["Gemm", "Relu", "Gemm", "Relu", "Gemm"]),
])
def test_onnx_runtime_acts_as_the_policy(tmp_path, activation, normalise, ops):
    run = tmp_path / "run"
    config = {"iterations": 2, "batch_size": 2000, "envs": 4, "activation": activation,
              "normalize_observations": normalise}
    saferl.train(env="PointCircle", algo="cpo", config=config, out=str(run))
    assert os.access(CLI, os.X_OK), f"{CLI}: build saferl first (scripts/build.sh)"
    out = tmp_path / "policy.onnx"
    done = subprocess.run([CLI, "export", "--run", str(run), "--out", str(out)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "an ONNX model (float32)" in done.stdout

    model = onnx.load(str(out))
    onnx.checker.check_model(model, full_check=True)
    assert [n.op_type for n in model.graph.node] == ops
    assert model.producer_name == "saferl" and model.opset_import[0].version == 13

    policy = saferl.load(str(run))
    session = onnxruntime.InferenceSession(str(out), providers=["CPUExecutionProvider"])
    rng = np.random.default_rng(1)
    # observations near the data and far out (where the normaliser clips)
    obs = np.concatenate([rng.normal(size=(64, 9)), 40 * rng.normal(size=(16, 9))])
    got = session.run(["action"], {"observation": obs.astype(np.float32)})[0]
    expected = policy.act(obs, deterministic=True)
    assert got.shape == expected.shape == (80, 2)
    np.testing.assert_allclose(got, expected, rtol=1e-5, atol=1e-5 * np.abs(expected).max())


def test_python_export_writes_the_clis_files(tmp_path):
    """Policy.export writes what `saferl export` writes, byte for byte (ONNX and the header), the
    ONNX model acts as the policy in onnxruntime, and a bad name is refused before anything is
    written (an unknown extension, the run's own checkpoint)."""
    run = tmp_path / "run"
    saferl.train(env="PointCircle", algo="cpo", config={"iterations": 2, "batch_size": 2000, "envs": 4}, out=str(run))
    policy = saferl.load(str(run))
    for name, extra in (("policy.onnx", []), ("policy.hpp", ["--namespace", "robot"])):
        ours = tmp_path / ("python-" + name)
        assert policy.export(ours, **({"namespace": "robot"} if extra else {})) == ours
        cli = tmp_path / ("cli-" + name)
        done = subprocess.run([CLI, "export", "--run", str(run), "--out", str(cli)] + extra, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert ours.read_bytes() == cli.read_bytes(), name
    session = onnxruntime.InferenceSession(str(tmp_path / "python-policy.onnx"), providers=["CPUExecutionProvider"])
    obs = np.random.default_rng(2).normal(size=(16, 9))
    np.testing.assert_allclose(session.run(["action"], {"observation": obs.astype(np.float32)})[0],
                               policy.act(obs, deterministic=True), rtol=1e-5, atol=1e-5)
    with pytest.raises(ValueError, match="name an ONNX model"):
        policy.export(tmp_path / "policy.txt")
    before = (run / "checkpoint.bin").read_bytes()
    with pytest.raises(ValueError, match="own checkpoint.bin"):
        policy.export(run / "checkpoint.bin")
    assert (run / "checkpoint.bin").read_bytes() == before
    assert not (tmp_path / "policy.txt").exists()
