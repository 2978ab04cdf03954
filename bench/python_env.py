#!/usr/bin/env python3
"""Env.step from Python against the same physics steps in a C++ loop, and vehsim.race against the
command line, on one core. Prints a Markdown table.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_env.py
"""
import os
import pathlib
import subprocess
import time

import vehsim
from vehsim import _vehsim

ROOT = pathlib.Path(__file__).resolve().parents[1]
STEPS = 30000
REPEATS = 3


def python_steps(world, vehicle, action):
    env = vehsim.Env(world, vehicle=vehicle)
    best = float("inf")
    for _ in range(REPEATS):
        env.reset()
        done, elapsed = 0, 0.0
        while done < STEPS:
            t0 = time.perf_counter()
            terminated = truncated = False
            while not (terminated or truncated) and done < STEPS:
                _, _, terminated, truncated, _ = env.step(action)
                done += 1
            elapsed += time.perf_counter() - t0
            if done < STEPS:
                env.reset()  # planning, not timed
        best = min(best, elapsed)
    return best


def cpp_steps(world, vehicle, action):
    return min(_vehsim._cpp_step_loop(world, vehicle, action, STEPS) for _ in range(REPEATS))


BIN = os.environ.get("VEHSIM_BIN", str(ROOT / "build" / "bin" / "vehsim"))


def race_walls(path, vehicle):
    """vehsim.race's wall time, the CLI's, and the CLI's less its start-up (`vehsim racers`)."""
    world = vehsim.World.load(str(path))
    py = min(_timed(lambda: vehsim.race(world, vehicle=vehicle)) for _ in range(REPEATS))
    cli = [BIN, "run", "--world", str(path), "--vehicle", vehicle]
    sh = min(_timed(lambda: subprocess.run(cli, check=True, capture_output=True)) for _ in range(REPEATS))
    start = min(_timed(lambda: subprocess.run([BIN, "racers"], check=True, capture_output=True)) for _ in range(REPEATS))
    return py, sh, sh - start


def _timed(fn):
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main():
    terrain_a = ROOT / "worlds" / "dd2438" / "terrainA.json"
    world = vehsim.World.load(str(terrain_a))
    print("| vehicle | Env.step from Python steps/s | C++ loop steps/s | Python overhead per step us |")
    print("|---|---|---|---|")
    for vehicle, action in (("drone", [15.0, 0.0]), ("car", [0.0, 0.5, 0.0, 0.0])):
        py, cpp = python_steps(world, vehicle, action), cpp_steps(world, vehicle, action)
        print("| %s | %.0f | %.0f | %.2f |" % (vehicle, STEPS / py, STEPS / cpp, (py - cpp) / STEPS * 1e6))
    print()
    print("| race on A | vehsim.race s | vehsim run s | vehsim run less its start-up s | ratio to that |")
    print("|---|---|---|---|---|")
    for vehicle in ("drone", "car"):
        py, cli, race_only = race_walls(terrain_a, vehicle)
        print("| %s | %.3f | %.3f | %.3f | %.3f |" % (vehicle, py, cli, race_only, py / race_only))


if __name__ == "__main__":
    main()
