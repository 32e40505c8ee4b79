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
