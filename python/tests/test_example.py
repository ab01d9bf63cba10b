"""examples/python/room_daylight.py runs and saves its plot."""

from __future__ import annotations

import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPT = ROOT / "examples" / "python" / "room_daylight.py"


def test_room_daylight_example(tmp_path):
    out = tmp_path / "df.png"
    proc = subprocess.run(
        [sys.executable, str(SCRIPT), "--spacing", "0.5", "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert "64 points at 0.85 m: daylight factor mean" in proc.stdout
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        pytest.skip("matplotlib is not installed: the example saves no plot")
    assert out.stat().st_size > 10_000
