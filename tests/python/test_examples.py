"""The scripts of examples/python/ run (with few iterations) and write what
they say."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR


def run_example(name, *args, cwd):
    return subprocess.run(
        [sys.executable, str(SOURCE_DIR / "examples" / "python" / name),
         *map(str, args)],
        cwd=cwd, capture_output=True, text=True, check=False,
        env=dict(os.environ, MPLBACKEND="Agg"))


def test_case_study_example_plots_the_curves(tmp_path):
    done = run_example("case_study.py", "curves.png", 3, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[:3] == ["iter 0 planned 0.0", "iter 1 planned 0.751",
                         "iter 2 planned 0.966"]
    assert lines[3].startswith("max_iterations after 3 iterations; oracle 1.0")
    png = (tmp_path / "curves.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 10000


def test_perturbed_truth_example_learns_the_real_world(tmp_path):
    done = run_example("perturbed_truth.py", 3, 1, cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split()[1] for line in lines[:3]] == ["0", "1", "2"]
    last = lines[3]
    assert last.startswith("max_iterations after 3 iterations (3 executions)")
    error = float(last.split("real piles ")[1].split()[0])
    prior = float(last.split("prior: ")[1].rstrip(")"))
    assert error < prior / 2
    assert list(tmp_path.iterdir()) == []  # it writes nothing
