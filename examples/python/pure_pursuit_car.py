#!/usr/bin/env python3
"""A car controller in Python against vehsim.Env: pure pursuit along the built-in planner's
racing line with a speed from the curvature ahead and a proportional throttle and brake.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/pure_pursuit_car.py worlds/dd2438/terrainA.json
"""
import math
import sys

import numpy as np

import vehsim

WHEELBASE_M = 2.87          # the course car's
MAX_STEER_RAD = math.radians(25)
REAR_AXLE_BEHIND_M = 1.6    # of the body origin the race measures
LOOKAHEAD_M, LOOKAHEAD_PER_MPS = 3.0, 0.25
TOP_SPEED_MPS = 14.0
LATERAL_MPS2 = 5.0          # speed from the curvature: v^2 k <= this
PREVIEW_M = 25.0            # curvature is looked for this far ahead
SPEED_GAIN = 0.5            # pedal per m/s of speed error


class PurePursuitCar:
    def __init__(self, plan):
        self.line = plan["racing_line"] if len(plan["racing_line"]) else plan["path"]
        seg = np.linalg.norm(np.diff(self.line, axis=0), axis=1)
        self.s = np.concatenate([[0.0], np.cumsum(seg)])
        self.curv = self._curvature()
        self.i = 0

    def _curvature(self):
        p = self.line
        k = np.zeros(len(p))
        a, b, c = p[1:-1] - p[:-2], p[2:] - p[1:-1], p[2:] - p[:-2]
        den = np.linalg.norm(a, axis=1) * np.linalg.norm(b, axis=1) * np.linalg.norm(c, axis=1)
        cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
        k[1:-1] = np.where(den > 1e-9, 2 * np.abs(cross) / np.maximum(den, 1e-9), 0.0)
        return k

    def __call__(self, obs):
        h = obs["heading_rad"]
        fwd = np.array([math.cos(h), math.sin(h)])
        rear = obs["position_m"][[0, 2]] - REAR_AXLE_BEHIND_M * fwd
        window = slice(self.i, min(len(self.line), self.i + 80))
        self.i += int(np.argmin(np.linalg.norm(self.line[window] - rear, axis=1)))
        v = obs["speed_mps"]
        ld = LOOKAHEAD_M + LOOKAHEAD_PER_MPS * abs(v)
        j = min(len(self.line) - 1, int(np.searchsorted(self.s, self.s[self.i] + ld)))
        to = self.line[j] - rear
        alpha = math.atan2(to[1], to[0]) - h
        alpha = math.atan2(math.sin(alpha), math.cos(alpha))
        delta = math.atan2(2 * WHEELBASE_M * math.sin(alpha), max(np.linalg.norm(to), 1.0))
        steering = float(np.clip(-delta / MAX_STEER_RAD, -1, 1))  # the course's +1 steers right
        ahead = (self.s >= self.s[self.i]) & (self.s <= self.s[self.i] + PREVIEW_M)
        k = float(self.curv[ahead].max()) if ahead.any() else 0.0
        target = min(TOP_SPEED_MPS, math.sqrt(LATERAL_MPS2 / k) if k > 1e-6 else TOP_SPEED_MPS)
        u = SPEED_GAIN * (target - v)
        return np.array([steering, max(0.0, min(1.0, u)), -max(0.0, min(1.0, -u)) if v > 2.5 else 0.0, 0.0])


def drive(world):
    return vehsim.Env(world, vehicle="car").run(lambda info: PurePursuitCar(info["plan"]))


if __name__ == "__main__":
    r = drive(vehsim.World.load(sys.argv[1] if len(sys.argv) > 1 else "worlds/dd2438/terrainA.json"))
    print(r)
