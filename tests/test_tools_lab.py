"""make lab starts JupyterLab on notebooks/ (tools/check_lab.py: a free port, a token, /lab answers 200, a clean stop)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_make_lab_serves_lab_and_stops_cleanly():
    done = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "check_lab.py"), "--timeout", "60"],
        cwd=ROOT, capture_output=True, text=True, timeout=150,
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "/lab answered 200" in done.stdout
    assert "stopped by POST /api/shutdown" in done.stdout
