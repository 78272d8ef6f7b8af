"""metrics and motion stay light: neither pulls in pybullet or torch (ARCHITECTURE.md)."""

from __future__ import annotations

import subprocess
import sys


def test_metrics_and_motion_import_neither_pybullet_nor_torch():
    code = (
        "import sys, clasp_cli.metrics, clasp_cli.motion; "
        "print(','.join(m for m in ('pybullet', 'torch') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == ""
