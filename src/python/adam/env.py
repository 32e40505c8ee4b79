"""adam.Env: a Gymnasium-style environment for closed-loop control (docs/python.md), without
depending on Gymnasium. The physics, the protocol's settling and trial perturbations, the
guards and the noise are adam::Episode's (docs/controllers.md, "Driven from outside")."""
import numpy as np

from ._adam import _Episode


class Box:
    """A box of real vectors, as Gymnasium's spaces.Box: shape, low, high, dtype."""

    def __init__(self, low, high):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.shape = self.low.shape
        self.dtype = np.dtype(np.float64)

    def sample(self, rng=None):
        """A point drawn uniformly in the box (bounded coordinates; unbounded ones draw a normal)."""
        rng = rng if rng is not None else np.random.default_rng()
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        x = rng.uniform(lo, hi)
        free = ~(np.isfinite(self.low) & np.isfinite(self.high))
        x[free] = rng.standard_normal(int(free.sum()))
        return x

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.shape}, float64)"


class Env:
    """A robot as an environment: the policy's action is one target angle (rad, from the
    initial angle) per powered hinge, held for one control period (1 / control_hz s); the
    observation is the sensors (observation_names); the reward is the gain of the trial's
    fitness (distance, or progress towards the target with target=). Episodes are the
    protocol's trials: reset(seed=s) starts trial 0 of trial seed s, each later reset() the
    next trial. Simulation options as keywords, as adam.simulate takes them."""

    metadata = {"render_modes": []}

    def __init__(self, robot, ignore_protocol=False, **options):
        self._episode = _Episode(robot, ignore_protocol, **options)
        e = self._episode
        self.action_space = Box(e.action_low, e.action_high)
        self.observation_space = Box(e.observation_low, e.observation_high)
        self.action_names = e.action_names
        self.observation_names = e.observation_names
        self.control_hz = e.control_hz
        self.time_s = e.time_s
        self._seed = e.trial_seed
        self._trial = -1

    def reset(self, seed=None, options=None):
        """Starts the next trial (trial 0 of `seed` when given); returns (observation, info)."""
        if options:
            raise TypeError("Env.reset takes no options: give simulation options to Env(...)")
        if seed is not None:
            if int(seed) < 0:
                raise ValueError(f"seed: expected >= 0, got {seed}")
            self._seed, self._trial = int(seed), -1
        self._trial += 1
        obs = self._episode.reset(self._seed, self._trial)
        return obs, {"trial_seed": self._seed, "trial": self._trial}

    def step(self, action):
        """Holds `action` for one control period: (observation, reward, terminated, truncated, info)."""
        if self._trial < 0:
            raise RuntimeError("Env.step before reset()")
        return self._episode.step(action)

    def open_loop_action(self, t):
        """The robot's own sine targets at measured time t (s): its open-loop gait as a policy."""
        return self._episode.open_loop_action(t)

    @property
    def state_hash(self):
        """FNV-1a of the bodies' state now: equal runs, equal hash."""
        return self._episode.state_hash

    @property
    def unwrapped(self):
        return self

    def close(self):
        pass
