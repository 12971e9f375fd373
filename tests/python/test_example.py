"""examples/05_python_plan_time_execute.py runs (MPLBACKEND=Agg) and writes its PNG."""
import os
import subprocess
import sys

from conftest import SOURCE


def test_the_example_plans_times_executes_and_plots(fresh_dir):
    out = os.path.join(fresh_dir, "run.png")
    script = os.path.join(SOURCE, "examples", "05_python_plan_time_execute.py")
    env = dict(os.environ, MPLBACKEND="Agg", MPLCONFIGDIR=fresh_dir)
    done = subprocess.run([sys.executable, script, out], capture_output=True, text=True, env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "executed: completed" in done.stdout
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(out) > 10000
