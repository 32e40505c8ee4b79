"""Adam from Python: robots, simulation, fitness, an ask/tell problem, a control environment
and evolution (docs/python.md).

    import adam
    robot = adam.load("data/quadruped.adam")
    result = adam.simulate(robot, trials=4, trial_seed=1)
    print(result.score, result.state_hash)
"""
from ._adam import (  # noqa: F401  (the module's interface)
    Problem,
    Robot,
    ScriptError,
    SimulationResult,
    ValidationError,
    algorithms,
    check,
    default_options,
    evolve,
    export,
    fidelity,
    load,
    option_names,
    optimize,
    parse,
    simulate,
)
from .env import Box, Env  # noqa: F401

__all__ = [
    "Box", "Env", "Problem", "Robot", "ScriptError", "SimulationResult", "ValidationError", "algorithms", "check",
    "default_options", "evolve", "export", "fidelity", "load", "option_names", "optimize", "parse", "simulate",
]
