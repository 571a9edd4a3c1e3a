"""saferl report: one HTML page of runs, loaded in a real headless browser (Debian's Chromium):
the learning-curve figure is drawn (the screenshot holds the curves' colours where the figure
is), the table's numbers are scripts/summarize.py's, every run's config is on the page."""

import os
import re
import shutil
import subprocess
import sys

import imageio.v3 as iio
import numpy as np
import pytest
import saferl

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
CLI = os.path.join(ROOT, "build", "saferl")


def _chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    raise AssertionError("no Chromium on PATH: scripts/test.sh installs Debian's chromium for this test")


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    exp = tmp_path_factory.mktemp("exp")
    config = {"iterations": 3, "batch_size": 2000, "envs": 4}
    for label, algo, seed in (("cpo", "cpo", 0), ("cpo", "cpo", 1), ("trpo", "trpo", 0)):
        saferl.train(env="PointCircle", algo=algo, config=config, seed=seed, out=str(exp / f"{label}-seed{seed}"))
    assert os.access(CLI, os.X_OK), f"{CLI}: build saferl first (scripts/build.sh)"
    out = exp / "report.html"
    runs = sorted(str(p) for p in exp.iterdir() if p.is_dir())
    done = subprocess.run([CLI, "report", *runs, "--out", str(out), "--title", "smoke"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "2 label(s), 3 run(s)" in done.stdout
    return exp, out


def test_table_has_the_summary_scripts_numbers(report):
    exp, out = report
    html = out.read_text()
    summary = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "summarize.py"), str(exp)],
                             capture_output=True, text=True, check=True).stdout
    expected = [line.strip("|").split(" | ") for line in summary.splitlines() if re.match(r"\| (cpo|trpo) \|", line)]
    rows = re.findall(r"<tr><td>(.*?)</td></tr>", html)
    got = [r.split("</td><td>") for r in rows]
    assert len(expected) == 2 and [g[:7] for g in got] == [[c.strip() for c in e[:7]] for e in expected]
    for name in ("cpo-seed0", "cpo-seed1", "trpo-seed0"):
        assert f"<summary>{exp / name}</summary>" in html
    assert html.count("algo: cpo") == 2 and html.count("algo: trpo") == 1


def test_the_page_renders_its_figure_in_a_browser(report, tmp_path):
    _, out = report
    shot = tmp_path / "shot.png"
    browser = [_chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars"]
    dom = subprocess.run(browser + ["--dump-dom", f"file://{out}"], capture_output=True, text=True, timeout=120)
    assert dom.returncode == 0, dom.stderr
    assert "<svg" in dom.stdout and 'id="summary"' in dom.stdout and "average return" in dom.stdout
    done = subprocess.run(browser + [f"--screenshot={shot}", "--window-size=1300,900", f"file://{out}"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0 and shot.exists(), done.stderr
    image = iio.imread(shot)[..., :3].astype(int)
    # the curves' colours (the first two labels: #1f77b4 and #d62728) are drawn in the figure's area
    figure = image[80:560]
    for colour in ((0x1F, 0x77, 0xB4), (0xD6, 0x27, 0x28)):
        near = (np.abs(figure - np.array(colour)).max(axis=2) < 40).sum()
        assert near > 200, f"the figure shows {near} pixels of colour {colour}"
