"""Lap-time baselines for your own racers from Python, in the file format of
`vehsim race --write-baseline` and judged by the same rules as `vehsim race --check` (slower by
more than the tolerance, not finishing or any collision regresses; faster passes).

    import vehsim, vehsim.regression as reg
    def mine(world, seed):
        return vehsim.race(world, seed=seed, controller=my_controller)
    reg.write("mine.json", [mine(vehsim.World.load(p), 1) for p in paths], racer="mine")
    rows, regressions = reg.check("mine.json", mine, racer="mine", worlds=["worlds/dd2438"])
"""
import json as _json
import os

from . import World, _vehsim

__all__ = ["write", "check"]


def write(path, results, racer=None, tolerance=0.01):
    """Writes a baseline of `results` (vehsim.Result), under the name `racer` when given."""
    _vehsim.write_baseline(str(path), [r._core for r in results], racer, float(tolerance))


def _world_file(name, worlds):
    for d in worlds:
        f = os.path.join(str(d), name + ".json")
        if os.path.exists(f):
            return f
    raise ValueError("%s: world '%s' is in none of the worlds directories %s" % ("baseline", name, list(worlds)))


def check(path, race, racer, worlds, tolerance=None):
    """Races again every run of baseline `path` whose racer is `racer`, through
    race(world, seed) -> vehsim.Result, and compares. Returns (rows, regressions): one dict per
    run with world, seed, old_s, new_s, verdict, regression."""
    base_tolerance, texts = _vehsim.read_baseline(str(path))
    runs = [_json.loads(t) for t in texts]
    tol = base_tolerance if tolerance is None else float(tolerance)
    rows, regressions = [], 0
    for index, run in enumerate(runs):
        if run["racer"] != racer:
            continue
        result = race(World.load(_world_file(run["world"], worlds)), run["seed"])
        regression, verdict = _vehsim.compare_run(str(path), index, result._core, tol)
        rows.append({"world": run["world"], "seed": run["seed"], "old_s": run["race_time_s"],
                     "new_s": result.race_time_s, "verdict": verdict, "regression": regression})
        regressions += regression
    if not rows:
        raise ValueError("%s: field 'runs': no baseline run of racer '%s'" % (path, racer))
    return rows, regressions
