"""scripts/summarize.py: the tables in the docs are what their committed data gives (--check), and
the check fails, naming the line, when a table's number is not its data's; the share of iterations
over 1.2 x the limit is counted from the 51st iteration on."""

import csv
import os
import shutil
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SCRIPT = os.path.join(ROOT, "scripts", "summarize.py")


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def test_the_results_pages_tables_are_their_datas():
    done = run("--check", os.path.join(ROOT, "docs", "RESULTS.md"))
    assert done.returncode == 0, done.stdout + done.stderr
    assert "table(s), each what its data gives" in done.stdout and " 0 table(s)" not in done.stdout


def test_a_table_that_is_not_its_datas_fails_the_check(tmp_path):
    # a copy of one committed experiment, inside the repository's tree as the markers require
    page = tmp_path / "page.md"
    rel = os.path.relpath(os.path.join(ROOT, "experiments", "results", "algorithms-ant"), ROOT)
    page.write_text(f"# page\n\n<!-- summarize: {rel} -->\n<!-- end summarize -->\n\ntext after\n")
    assert run("--update", str(page)).returncode == 0
    text = page.read_text()
    assert "| trpo_lag | 1 | 500 | 10,000,000 | 3073.0 +- 0.0 | 24.71 +- 0.00 |" in text
    assert text.endswith("<!-- end summarize -->\n\ntext after\n")
    assert run("--check", str(page)).returncode == 0
    page.write_text(text.replace("24.71 +- 0.00", "21.00 +- 0.00"))
    done = run("--check", str(page))
    assert done.returncode == 1 and "21.00 +- 0.00" in done.stdout and "24.71 +- 0.00" in done.stdout


def test_the_share_over_the_limit_counts_after_iteration_50(tmp_path):
    exp = tmp_path / "exp"
    run_dir = exp / "x-seed0"
    run_dir.mkdir(parents=True)
    (run_dir / "config.yaml").write_text("env: PointCircle\ncost_limit: [10]\n")
    # 60 iterations: the first 50 far over the limit (not counted), then 3 of 10 above 12
    costs = [100.0] * 50 + [12.5, 13, 20, 12, 11, 5, 0, 9, 10, 11.9]
    with open(run_dir / "progress.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["iteration", "env_steps", "episode_return", "episode_cost", "time_sample_s", "time_update_s"])
        for i, c in enumerate(costs, 1):
            w.writerow([i, 1000 * i, 1.0, c, 0.5, 0.5])
    done = run(str(exp))
    assert done.returncode == 0, done.stderr
    assert "| 30% |" in done.stdout
