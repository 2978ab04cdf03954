#!/usr/bin/env python3
"""A drone controller in Python against vehsim.Env: PD tracking of the built-in planner's timed
trajectory, a = a_ref + kp (p_ref - p) + kd (v_ref - v), run 10% slower than planned (the
reference is interpolated linearly here, not along the planner's exact segments).

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pd_drone.py worlds/dd2438/terrainA.json
"""
import sys

import numpy as np

import vehsim

KP, KD = 16.0, 8.0  # 1/s^2, 1/s: critically damped at 4 rad/s
SLOWER = 0.9        # the reference is flown at this share of its planned speed


class PdDrone:
    def __init__(self, plan):
        self.cols = {name: plan["trajectory"][:, k] for k, name in enumerate(plan["trajectory_columns"])}

    def ref(self, name, t):
        return np.interp(t, self.cols["t"], self.cols[name])

    def __call__(self, obs):
        t = obs["time_s"] * SLOWER
        p, v = obs["position_m"], obs["velocity_mps"]
        a = []
        for axis, (pos, vel, acc) in enumerate((("x", "vx", "ax"), ("z", "vz", "az"))):
            i = 0 if axis == 0 else 2
            a.append(SLOWER ** 2 * self.ref(acc, t) + KP * (self.ref(pos, t) - p[i]) +
                     KD * (SLOWER * self.ref(vel, t) - v[i]))
        return np.array(a)


def fly(world, seed=1):
    return vehsim.Env(world, vehicle="drone", seed=seed).run(lambda info: PdDrone(info["plan"]))


if __name__ == "__main__":
    r = fly(vehsim.World.load(sys.argv[1] if len(sys.argv) > 1 else "worlds/dd2438/terrainA.json"))
    print(r)
