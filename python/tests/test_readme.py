"""The README's Python example runs as written, from the repository root."""

import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def test_the_readme_example_runs():
    readme = os.path.join(ROOT, "README.md")
    if not os.path.exists(os.path.join(ROOT, "tests", "data", "io", "leg.osim")):
        pytest.skip("tests/data is not in this checkout")
    with open(readme) as f:
        blocks = re.findall(r"```python\n(.*?)```", f.read(), flags=re.S)
    assert blocks, "README.md has no Python example"
    for block in blocks:
        run = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, timeout=120)
        assert run.returncode == 0, run.stderr
        # The four muscles of leg.osim (every class), each with a positive peak tendon force.
        forces = [float(line.split()[-2]) for line in run.stdout.splitlines() if line.endswith(" N")]
        assert len(forces) == 4 and all(f > 0 for f in forces), run.stdout
