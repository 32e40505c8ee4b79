"""adam.evolve: `adam evolve` from Python. The same options make the same run folder and the
same summary as the command; a progress function sees every generation, and stopping it
leaves a run that resumes to the uninterrupted run's result."""
import csv
import json
import os
import signal
import subprocess
import threading

import pytest

import adam
from conftest import ADAM_BIN, data, without_wall_times

BIN = os.path.abspath(ADAM_BIN)
WORM = os.path.abspath(data("worm.adam"))  # one name for both, as settings.json records it
TINY = {"evals": 40, "pop": 8, "seed": 3, "time": 1, "trials": 1, "threads": 1}


def flags(options):
    """The command line of keyword options: pop=8 is --pop 8, a list is comma-separated."""
    out = []
    for k, v in options.items():
        out += ["--" + k.replace("_", "-"), ",".join(map(str, v)) if isinstance(v, list) else str(v)]
    return out


def cli_evolve(folder, **options):
    """`adam evolve --json` into FOLDER/run, run from FOLDER (the paths in the summary are
    those of the Python run, made from its own folder)."""
    os.makedirs(folder, exist_ok=True)
    out = subprocess.run([BIN, "evolve", *flags(options), "--out", "run", "--quiet", "--json"], cwd=folder,
                         capture_output=True, text=True, check=False)
    return json.loads(out.stdout)


def py_evolve(folder, monkeypatch, **options):
    os.makedirs(folder, exist_ok=True)
    monkeypatch.chdir(folder)
    return adam.evolve(out="run", **options)


def rows(path):
    """A CSV file without its wall-clock columns (the only ones two equal runs differ in)."""
    with open(path) as f:
        table = list(csv.reader(f))
    keep = [i for i, name in enumerate(table[0]) if "wall" not in name]
    return [[row[i] for i in keep] for row in table]


def same_run(a, b):
    """Two run folders with the same log, evaluations and best robot."""
    for name in ("log.csv", "evaluations.csv"):
        assert rows(os.path.join(a, name)) == rows(os.path.join(b, name)), name
    with open(os.path.join(a, "best.adam")) as fa, open(os.path.join(b, "best.adam")) as fb:
        assert fa.read() == fb.read()


def summary(d):
    return without_wall_times({k: v for k, v in d.items() if k != "robot"})


@pytest.fixture(scope="module")
def cli_runs(tmp_path_factory):
    """The command's run of each algorithm with TINY's options, made once: {algorithm: (folder, summary)}."""
    runs = {}
    for algorithm in ("ga", "map-elites", "random"):
        folder = str(tmp_path_factory.mktemp("cli-" + algorithm))
        runs[algorithm] = (folder, cli_evolve(folder, algorithm=algorithm, **TINY))
    return runs


@pytest.mark.parametrize("algorithm", ["ga", "map-elites", "random"])
def test_evolve_is_adam_evolve(algorithm, cli_runs, tmp_path, monkeypatch):
    calls = []
    d = py_evolve(tmp_path, monkeypatch, algorithm=algorithm, progress=calls.append, **TINY)
    folder, expected = cli_runs[algorithm]
    assert summary(d) == without_wall_times(expected)
    assert not d["interrupted"] and d["evaluations"] == 40
    same_run(str(tmp_path / "run"), os.path.join(folder, "run"))
    assert os.path.exists(tmp_path / "run" / "report.html")
    # The best robot comes with its protocol: simulated alone, it scores its score.
    assert isinstance(d["robot"], adam.Robot)
    assert adam.simulate(d["robot"]).score == d["best_score_m"]
    # One call per generation, the initial population's included.
    assert [c["generation"] for c in calls] == list(range(len(calls))) and len(calls) == d["generations"] + 1
    assert calls[-1]["evaluations"] == 40 and calls[-1]["max_evaluations"] == 40
    assert calls[-1]["target_generations"] is None and max(c["best"] for c in calls) == d["best_score_m"]


def test_an_interrupted_run_resumes_to_the_same_run(cli_runs, tmp_path, monkeypatch):
    def stop_at_2(p):
        if p["generation"] == 2:
            raise KeyboardInterrupt

    d = py_evolve(tmp_path, monkeypatch, progress=stop_at_2, no_report=True, **TINY)
    assert d["interrupted"] and d["resume"] == "run" and d["generations"] == 2
    assert not os.path.exists(tmp_path / "run" / "report.html")
    seen = []
    done = adam.evolve(resume=d["resume"], progress=lambda p: seen.append(p["generation"]))
    assert not done["interrupted"] and seen[0] == 3
    folder, expected = cli_runs["ga"]
    assert done["best_score_m"] == expected["best_score_m"] and done["evaluations"] == expected["evaluations"]
    same_run(str(tmp_path / "run"), os.path.join(folder, "run"))


def test_ctrl_c_stops_after_the_generation_in_progress(tmp_path, monkeypatch):
    # SIGINT while the run is in C++ (no progress function): seen at the end of the generation.
    timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    try:
        d = py_evolve(tmp_path, monkeypatch, **dict(TINY, evals=1000000))
    finally:
        timer.cancel()
    assert d["interrupted"] and d["resume"] == "run" and d["evaluations"] < 1000000
    assert os.path.exists(tmp_path / "run" / "checkpoint.json")


def test_errors_name_the_option(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match="--bins needs --archive grid"):
        adam.evolve(out="a", archive="cvt", bins=[3, 3], **TINY)
    with pytest.raises(ValueError, match="--bins: expected whole numbers"):
        adam.evolve(out="a", bins="3,x", **TINY)
    with pytest.raises(ValueError, match="pop: expected 2 .. 1000000, got 1"):
        adam.evolve(out="a", pop=1)
    with pytest.raises(ValueError, match="mut: expected a number"):
        adam.evolve(out="a", mut="0.1")
    with pytest.raises(ValueError, match="--target"):
        adam.evolve(out="a", fitness="progress")
    with pytest.raises(ValueError, match="--evolve freezes"):
        adam.evolve(out="a", evolve=["phase"])
    with pytest.raises(ValueError, match="out"):
        adam.evolve(pop=4)
    with pytest.raises(TypeError, match="popp"):
        adam.evolve(out="a", popp=4)
    folded = adam.parse("STRUCTURE\n  Ha\n    P1(Hc)\n    P5(Hb)\nPARAMETERS\n  Hb.initAngle(-90)\n", "folded.adam")
    with pytest.raises(adam.ValidationError, match="folded.adam:4:8: modules 'Hc' and 'Hb' intersect"):
        adam.evolve(out="a", from_robot=folded, **TINY)
    assert not os.path.exists("a")  # refused before the folder is made

    def enough(p):
        raise RuntimeError("enough")

    with pytest.raises(RuntimeError, match="enough"):
        adam.evolve(out="b", progress=enough, **TINY)
    assert os.path.exists("b/checkpoint.json")  # stopped after the initial population, resumable
    with pytest.raises(ValueError, match="pop cannot be combined with resume"):
        adam.evolve(resume="b", pop=4)
    with pytest.raises(ValueError, match="time cannot be combined with resume"):
        adam.evolve(resume="b", time=2)
    with pytest.raises(TypeError, match="popp"):
        adam.evolve(resume="b", popp=4)


def test_from_robot_is_from(tmp_path, monkeypatch):
    options = {"evolve": "phase,amplitude", "evals": 24, "pop": 6, "seed": 5, "time": 1, "trials": 1, "threads": 1}
    expected = cli_evolve(str(tmp_path / "cli"), **{"from": WORM}, **options)
    d = py_evolve(tmp_path / "py", monkeypatch, from_robot=adam.load(WORM), no_report=True,
                  **dict(options, evolve=["phase", "amplitude"]))
    assert summary(d) == without_wall_times(expected)
    assert d["robot"].modules == adam.load(WORM).modules  # only parameters evolved
    same_run(str(tmp_path / "py" / "run"), str(tmp_path / "cli" / "run"))
