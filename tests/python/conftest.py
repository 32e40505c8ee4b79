"""Shared fixtures of the Python module's tests: the built `adam` executable (ADAM_BIN), the
data folder (ADAM_DATA) and a helper that runs a command and parses its --json output.
CTest sets both variables (tests/CMakeLists.txt); PYTHONPATH points at build/python."""
import json
import os
import subprocess
import threading

import pytest

ADAM_BIN = os.environ.get("ADAM_BIN", "build/adam")
DATA = os.environ.get("ADAM_DATA", "data")


def data(name):
    return os.path.join(DATA, name)


def cli_json(*args):
    """`adam ARGS --json` as a dict (stderr ignored, any exit code)."""
    out = subprocess.run([ADAM_BIN, *map(str, args), "--json"], capture_output=True, text=True, check=False)
    return json.loads(out.stdout)


def without_wall_times(d):
    """A report without its wall-clock figures, the only ones two equal runs may differ in."""
    if isinstance(d, dict):
        return {k: without_wall_times(v) for k, v in d.items() if "wall" not in k}
    if isinstance(d, list):
        return [without_wall_times(v) for v in d]
    return d


def ticks_during(work):
    """How often another Python thread ran (about every millisecond) while `work()` did: many
    times when `work` released the GIL, hardly at all when it held it."""
    ticks = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            ticks.append(1)
            done.wait(0.001)

    t = threading.Thread(target=tick)
    t.start()
    work()
    done.set()
    t.join()
    return len(ticks)


@pytest.fixture(scope="session")
def quadruped():
    import adam
    return adam.load(data("quadruped.adam"))


@pytest.fixture(scope="session")
def worm():
    import adam
    return adam.load(data("worm.adam"))
