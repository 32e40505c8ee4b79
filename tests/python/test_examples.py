"""The examples of examples/ run, with small budgets, and say what they claim."""
import os
import subprocess
import sys

import pytest

from conftest import data

SOURCE = os.environ.get("ADAM_SOURCE", ".")


def run(example, *args):
    env = dict(os.environ)
    out = subprocess.run([sys.executable, os.path.join(SOURCE, "examples", example), *map(str, args)],
                         capture_output=True, text=True, env=env, timeout=600, check=False)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_evaluate():
    out = run("evaluate.py", data("worm.adam"), "--time", 1, "--held-out", 2)
    assert "score " in out and "state hash" in out
    assert "dt/4" in out and "verdict:" in out


def test_tune_phases(tmp_path):
    out = run("tune_phases.py", data("quadruped.adam"), "--evals", 30, "--time", 1, "--out", tmp_path / "t.adam")
    assert "phases to tune" in out and "held-out median" in out
    assert (tmp_path / "t.adam").read_text().startswith("// protocol: ")


def test_random_policy():
    out = run("random_policy.py", data("worm.adam"), "--episodes", 2, "--time", 1)
    assert "random          episode 1" in out and "open-loop sine  mean return" in out


def test_the_readme_python_lines():
    # The README's "From Python" lines, run as written from the clone's root with the module built here.
    with open(os.path.join(SOURCE, "README.md")) as f:
        readme = f.read()
    block = readme[readme.index("## From Python"):readme.index("## The script in one example")]
    lines = [ln.strip() for ln in block.splitlines() if ln.startswith("    PYTHONPATH=build/python python3 ")]
    assert len(lines) == 3
    env = dict(os.environ)  # PYTHONPATH already points at this build's python/
    for line in lines:
        cmd = line.split("   #")[0].split()[2:]  # after PYTHONPATH=... python3
        if cmd[0] == "-c":
            cmd = ["-c", line.split("-c ", 1)[1].split("   #")[0].strip().strip("'")]
        else:
            cmd += ["--time", "1"] if "--time" not in cmd else []
            if "random_policy.py" in cmd[0]:
                cmd += ["--episodes", "1"]
            if "tune_phases.py" in cmd[0]:
                cmd[cmd.index("--evals") + 1] = "20"
                cmd[cmd.index("--time") + 1] = "1"
        out = subprocess.run([sys.executable, *cmd], capture_output=True, text=True, cwd=SOURCE, env=env, timeout=600)
        assert out.returncode == 0, (line, out.stderr)
