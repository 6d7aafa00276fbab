"""docs/tutorial.md runs as it says (issue 11: the study written from the docs alone)."""

import re
import subprocess
import sys
from pathlib import Path

TUTORIAL = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"


def test_tutorial_runs(tmp_path):
    blocks = re.findall(r"```python\n(.*?)```", TUTORIAL.read_text(), re.S)
    assert len(blocks) >= 6
    out = subprocess.run([sys.executable, "-c", "\n".join(blocks)], cwd=tmp_path, capture_output=True, text=True,
                         timeout=600)
    assert out.returncode == 0, out.stderr
    assert "150 large and 150 small discs" in out.stdout
    for name in ("poured.png", "compressed.png", "compressed.restart.npz", "final.vtm", "vtk/study.pvd"):
        assert (tmp_path / "out" / name).is_file(), name
