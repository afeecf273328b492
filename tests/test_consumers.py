"""The consumers in other languages pass every conformance vector and refuse corrupted tables."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.skipif(shutil.which("node") is None, reason="node (v18+) is not installed: the JS consumer cannot run")
def test_every_consumer_passes_the_vectors_and_rejects_corrupted_tables():
    result = subprocess.run(["bash", str(ROOT / "consumers" / "run")], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stdout + result.stderr
    lines = result.stdout.splitlines()
    assert any(re.fullmatch(r"[1-9][0-9]* passed, 0 failed", line) for line in lines)
    assert lines[-1].startswith("consumers: ") and lines[-1].endswith(" passed, 0 failed")
