"""docs/examples/strategy_sweep.py runs and writes its plot."""
import os
import subprocess
import sys

from conftest import ROOT


def test_strategy_sweep_example(tmp_path):
    out = tmp_path / "sweep.png"
    subprocess.run([sys.executable, str(ROOT / "docs/examples/strategy_sweep.py"), str(out), "48"], check=True,
                   cwd=ROOT, env=dict(os.environ))
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
