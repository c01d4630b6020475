"""The study of docs/python.md ("A study, notebook style") runs as it stands
there and draws its plot."""
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR


def study_code():
    text = (SOURCE_DIR / "docs" / "python.md").read_text(encoding="utf-8")
    found = re.search(r"<!-- study -->\n```python\n(.*?)\n```", text, re.S)
    assert found, "docs/python.md has no study"
    return found.group(1)


def test_the_study_runs_and_plots(tmp_path):
    # From the repository's root, as the text says, but writing elsewhere.
    (tmp_path / "examples").symlink_to(SOURCE_DIR / "examples")
    (tmp_path / "study.py").write_text(study_code(), encoding="utf-8")
    done = subprocess.run([sys.executable, "study.py"], cwd=tmp_path,
                          capture_output=True, text=True, check=False,
                          env=dict(os.environ, MPLBACKEND="Agg"))
    assert done.returncode == 0, done.stderr
    png = tmp_path / "lossy-study.png"
    assert png.read_bytes().startswith(b"\x89PNG") and \
        png.stat().st_size > 10000
    lines = done.stdout.splitlines()
    assert "satisfaction_executed" in lines[0] and len(lines) == 6
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "examples", "lossy-study.png", "study.py"]
