"""Every Python block of the user docs (docs/*.md) runs as written, from the repository root
(the README's is run by test_readme.py; the Rust blocks are doc tests, tests/docs.rs)."""

import glob
import os
import re
import subprocess
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def blocks():
    for path in sorted(glob.glob(os.path.join(ROOT, "docs", "*.md"))):
        with open(path) as f:
            for k, block in enumerate(re.findall(r"```python\n(.*?)```", f.read(), flags=re.S)):
                yield pytest.param(block, id=f"{os.path.basename(path)}-{k}")


@pytest.mark.parametrize("block", list(blocks()) or [pytest.param(None, id="none")])
def test_the_docs_python_blocks_run(block):
    if block is None:
        pytest.skip("docs/*.md has no Python block")
    if not os.path.exists(os.path.join(ROOT, "tests", "data", "io", "leg.osim")):
        pytest.skip("tests/data is not in this checkout")
    run = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
