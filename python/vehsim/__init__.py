"""vehsim from Python: load worlds, race the built-in racers or your own controller, step an
environment one 0.02 s physics step at a time, and plot or render the results.

    import vehsim
    world = vehsim.World.load("worlds/dd2438/terrainA.json")
    result = vehsim.race(world, vehicle="drone", seed=1)
    print(result.race_time_s, result.trajectory_hash)

Frames and units are the course's: the ground is the x-z plane, y points up, metres, seconds.
A bad input raises vehsim.InputError (a ValueError) with the same one line as the command line.
"""
import json as _json

import numpy as _np

from ._vehsim import InputError, World, load_plugin
from ._vehsim import racers as _racers
from . import _vehsim

__all__ = ["World", "InputError", "Result", "race", "racers", "options", "load_plugin", "Env", "Box", "plot",
           "regression"]

_SUBMODULES = ("plot", "regression")


def __getattr__(name):
    """vehsim.plot and vehsim.regression load on first use, so that `import vehsim` alone does not
    import matplotlib."""
    if name in _SUBMODULES:
        import importlib

        return importlib.import_module("." + name, __name__)
    raise AttributeError(f"module 'vehsim' has no attribute '{name}'")


def racers():
    """The registered racers as (name, vehicle, description) tuples."""
    return [tuple(r) for r in _racers()]


class Result:
    """One race. Every field of `vehsim run --json` is an attribute (race_time_s, collisions,
    trajectory_hash, ...) and `summary` holds them as a dict. `trajectory` maps the columns of
    trajectory.csv (t, x, y, z, vx, vy, vz, ax, ay, az, collisions, ground_y) to 1-D arrays, one
    value per physics step from the release. `plan` holds the planned `path` and `racing_line`
    (N x 2 arrays of x, z) and the timed `trajectory` (rows of `trajectory_columns`)."""

    def __init__(self, core, world):
        self._core = core
        self._world = world
        self.summary = _json.loads(core.summary_json)
        for key, value in self.summary.items():
            setattr(self, key, value)
        self.trajectory = core.trajectory
        self.plan = core.plan

    def snapshot(self, path, view="top", size=(1600, 1200)):
        """Renders the race to a PNG with the C++ renderer (view "top" or "oblique")."""
        self._core.snapshot(self._world, str(path), view, int(size[0]), int(size[1]))

    def video(self, path, view="top", size=(1280, 720), fps=30, speed=1):
        """Renders the race to a video: H.264 in MP4 for a path ending in .mp4, an animated GIF
        for .gif. view: "top", "oblique" or "chase"; speed: playback factor (2 = twice real
        time). The file is written whole or not at all."""
        self._core.video(self._world, str(path), view, int(size[0]), int(size[1]), float(fps), float(speed))

    def write(self, directory):
        """Writes trajectory.csv, plan.json and summary.json, as `vehsim run --out`."""
        self._core.write_outputs(str(directory))

    def __repr__(self):
        state = "finished in %.2f s" % self.race_time_s if self.finished else "did not finish"
        return "<vehsim.Result %s %s: %s, %d collisions>" % (self.world, self.racer, state, self.collisions)


def replay(results, path, view="top", size=(1280, 720), fps=30, speed=1):
    """A ghost replay: several races of one world drawn on one clock into a video (.mp4 or
    .gif), each in its own colour and labelled by its racer or seed, whichever differs, with a
    live leaderboard of the gaps to the leader."""
    results = list(results)
    if len(results) < 2:
        raise ValueError("replay: give two or more results")
    racers = {r.racer for r in results}
    seeds = {r.seed for r in results}
    labels = []
    for k, r in enumerate(results):
        parts = ([r.racer] if len(racers) > 1 else []) + (["SEED %d" % r.seed] if len(seeds) > 1 else [])
        labels.append(" ".join(parts) or "RUN %d" % (k + 1))
    _vehsim.replay([r._core for r in results], results[0]._world, labels, str(path), view, int(size[0]),
                 int(size[1]), float(fps), float(speed))


def _option_values(options):
    """{name: number or bool} as the core takes it (true/false as 1/0)."""
    return {str(k): float(v) for k, v in (options or {}).items()}


def options(racer=None):
    """The race options (racer=None) or a racer's tuning parameters that `options=` takes by
    name, as (name, kind, min, max, default, help) tuples; `vehsim racers --params` lists the same."""
    return [tuple(o) for o in _vehsim.option_specs(racer)]


def race(world, vehicle="drone", seed=1, racer=None, controller=None, collision_penalty=True, options=None):
    """Races `world` once and returns a Result equal to the command line's for the same world,
    racer and seed (trajectory hash included).

    vehicle: the built-in racer "drone" or "car"; racer: any registered racer by name instead.
    controller: a Python callable obs -> action that replaces the racer's controller (the racer
    still plans; obs and action as in Env). Such a result's racer is "python:<racer>".
    options: race options and the racer's parameters by name, e.g. {"give_up_s": 60,
    "slow_share": 0.8} (see vehsim.options()); a name neither has, or a value out of its range,
    raises InputError.
    """
    if isinstance(world, str):
        world = World.load(world)
    core = _vehsim.race(world, vehicle, int(seed), racer, controller, bool(collision_penalty), _option_values(options))
    return Result(core, world)


class Box:
    """A box-shaped space, as Gymnasium describes one: shape, low, high, dtype."""

    def __init__(self, low, high, dtype=_np.float64):
        self.low = _np.asarray(low, dtype=dtype)
        self.high = _np.asarray(high, dtype=dtype)
        self.shape = self.low.shape
        self.dtype = _np.dtype(dtype)

    def contains(self, x):
        x = _np.asarray(x, dtype=self.dtype)
        return x.shape == self.shape and bool(_np.all(x >= self.low) and _np.all(x <= self.high))

    def __repr__(self):
        return "Box(low=%s, high=%s, shape=%s, dtype=%s)" % (self.low, self.high, self.shape, self.dtype)


_INF = _np.inf
_ACCEL_LIMIT = 15.0  # the course's |a| limit; larger commands are clipped to it


class Env:
    """A race as a reset/step environment shaped like Gymnasium's (without importing it).
    One step is one 0.02 s physics step of the same simulation the command line races.

    reset(seed=None) -> (obs, info): plans with the built-in racer (info["plan"] holds its path,
    racing line and timed trajectory, for a controller to track) and releases the vehicle.
    step(action) -> (obs, reward, terminated, truncated, info).

    obs: time_s, position_m (x, y, z), velocity_mps (x, y, z), collisions, and max_accel_mps2 for
    the drone, heading_rad, speed_mps and steering for the car.
    action: the drone's desired acceleration [ax, az] in m/s^2 ([ax, ay, az] over a heightfield),
    clipped as the course does (|a| <= 15, then |v| <= 15); the car's
    [steering, accel, footbrake, handbrake] in the course's Move ranges (-1..1, 0..1, -1..0, 0..1),
    clipped to them.
    reward: metres of progress along the plan's racing line since the last step, less
    Env.collision_penalty (10) per new collision. terminated: the goal rule is met (or the car
    rolled over, info["retired"]); truncated: 150 s passed. info: collisions, finished, retired,
    progress_m.
    """

    collision_penalty = _vehsim.EnvCore.collision_penalty

    def __init__(self, world, vehicle="drone", seed=1, racer=None, collision_penalty=True, options=None):
        if isinstance(world, str):
            world = World.load(world)
        self.world = world
        self._core = _vehsim.EnvCore(world, vehicle, int(seed), racer, bool(collision_penalty), _option_values(options))
        self.vehicle = self._core.vehicle
        self.observation_space = {
            "time_s": Box(0.0, _INF),
            "position_m": Box([-_INF] * 3, [_INF] * 3),
            "velocity_mps": Box([-_INF] * 3, [_INF] * 3),
        }
        if self.vehicle == "car":
            self.observation_space["heading_rad"] = Box(-_np.pi, _np.pi)
            self.observation_space["speed_mps"] = Box(-_INF, _INF)
            self.observation_space["steering"] = Box(-1.0, 1.0)
            self.action_space = Box([-1.0, 0.0, -1.0, 0.0], [1.0, 1.0, 0.0, 1.0])
        else:
            n = 3 if self._core.flies_3d else 2
            self.action_space = Box([-_ACCEL_LIMIT] * n, [_ACCEL_LIMIT] * n)

    def reset(self, seed=None):
        return self._core.reset(None if seed is None else int(seed))

    def step(self, action):
        return self._core.step(_np.asarray(action, dtype=_np.float64))

    def result(self):
        """The episode so far as a Result (summary, trajectory, hash)."""
        return Result(self._core.result(), self.world)

    def run(self, make_controller, seed=None):
        """One whole episode: reset, controller = make_controller(info) (info["plan"] holds the
        plan to track), then step(controller(obs)) until terminated or truncated. Returns the
        episode's Result."""
        obs, info = self.reset(seed)
        controller = make_controller(info)
        terminated = truncated = False
        while not (terminated or truncated):
            obs, _, terminated, truncated, _ = self.step(controller(obs))
        return self.result()
