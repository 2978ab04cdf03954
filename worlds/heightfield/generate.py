#!/usr/bin/env python3
"""Writes the synthetic heightfield worlds of this directory (run from anywhere):

- terrainA_hills: the course's terrain A over rolling hills (0-7 m, grades up to about 0.4),
  its walls standing on them.
- rough: rough ground on the scale of a car, at 1 m samples over 240 m: fractal noise (a quarter
  of the samples steeper than grade 0.15), steps of 1, 1.5 and 3.5 m each with one ramp through
  it, a washboard band and potholes (about -5 to +6 m in all); walls round it and two inside.
- limits: a world made to test the racers' limits: a start valley, a ridge whose south face
  (grade 1.5) no car can climb while its north face (grade 0.35) can be, a wall between the two
  lanes, a sharp crest (vertical radius 15 m) on the way down, and a goal valley.

Heights are written as text grids (one row per z sample, one column per x sample, metres).
"""
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))


def write_grid(name, xs, zs, h):
    with open(os.path.join(HERE, name), "w") as f:
        for z in zs:
            f.write(" ".join("%.3f" % h(x, z) for x in xs) + "\n")


def write_walled_world(name, x_cells, z_cells, cell, wall, h, start, goal):
    """Writes NAME.json and its heights NAME.txt (1 m samples of h): x_cells by z_cells cells of
    `cell` metres, walls on the border and where wall(i, j) holds, start and goal (x, z)."""
    trav = [[1.0 if i in (0, x_cells - 1) or j in (0, z_cells - 1) or wall(i, j) else 0.0
             for j in range(z_cells)] for i in range(x_cells)]
    write_grid(name + ".txt", samples(0, x_cells * cell, 1.0), samples(0, z_cells * cell, 1.0), h)
    world = {"x_low": 0.0, "x_high": x_cells * cell, "x_N": x_cells,
             "z_low": 0.0, "z_high": z_cells * cell, "z_N": z_cells,
             "traversability": trav,
             "start_pos": {"x": start[0], "y": 0.0, "z": start[1]},
             "goal_pos": {"x": goal[0], "y": 0.0, "z": goal[1]},
             "heightfield": {"file": name + ".txt"}}
    with open(os.path.join(HERE, name + ".json"), "w") as f:
        json.dump(world, f)


def samples(lo, hi, step):
    n = int(round((hi - lo) / step))
    return [lo + (hi - lo) * k / n for k in range(n + 1)]


def terrain_a_hills():
    with open(os.path.join(HERE, "..", "dd2438", "terrainA.json")) as f:
        world = json.load(f)
    world.pop("file_name", None)

    def h(x, z):
        return (3.0 + 2.5 * math.sin(2 * math.pi * x / 80) * math.cos(2 * math.pi * z / 110) +
                1.5 * math.sin(2 * math.pi * (x + z) / 60))

    write_grid("terrainA_hills.txt", samples(world["x_low"], world["x_high"], 2.0),
               samples(world["z_low"], world["z_high"], 2.0), h)
    world["heightfield"] = {"file": "terrainA_hills.txt"}
    with open(os.path.join(HERE, "terrainA_hills.json"), "w") as f:
        json.dump(world, f)


def crest_descent(x):
    """Plateau at 10 m to x = 150, a convex arc of radius 15 m down to grade -0.35, a straight
    descent, a concave arc of radius 30 m, then the valley floor at 0 m."""
    r_crest, r_sag, grade = 15.0, 30.0, 0.35
    x0 = 150.0
    x1 = x0 + r_crest * grade / math.sqrt(1 + grade * grade)  # end of the crest arc
    y1 = 10.0 - (r_crest - math.sqrt(r_crest ** 2 - (x1 - x0) ** 2))
    sag_dx = r_sag * grade / math.sqrt(1 + grade * grade)
    sag_dy = r_sag - math.sqrt(r_sag ** 2 - sag_dx ** 2)
    x2 = x1 + (y1 - sag_dy) / grade  # start of the sag arc
    x3 = x2 + sag_dx
    if x <= x0:
        return 10.0
    if x <= x1:
        return 10.0 - (r_crest - math.sqrt(r_crest ** 2 - (x - x0) ** 2))
    if x <= x2:
        return y1 - grade * (x - x1)
    if x <= x3:
        return r_sag - math.sqrt(r_sag ** 2 - (x3 - x) ** 2)
    return 0.0


def limits():
    x_cells, z_cells, cell = 30, 12, 10.0
    # South lane z < 55: a 10 m face at grade 1.5 from x = 60; north lane: grade 0.35.
    def h(x, z):
        grade = 1.5 if z < 55 else 0.35
        rise = min(10.0, max(0.0, grade * (x - 60)))
        return rise if x < 150 else crest_descent(x)

    # The wall between the lanes: x 40-150, z 50-60.
    write_walled_world("limits", x_cells, z_cells, cell, lambda i, j: 4 <= i <= 14 and j == 5, h,
                       (20.0, 30.0), (260.0, 30.0))


class ValueNoise:
    """Smooth value noise on a lattice of `cell` metres: random heights at the lattice points,
    blended with a smoothstep. Deterministic for a seed."""

    def __init__(self, seed, cell):
        self.seed, self.cell = seed, cell

    def lattice(self, i, j):
        # A hash of the lattice point, mapped to [-1, 1].
        n = (i * 73856093) ^ (j * 19349663) ^ (self.seed * 83492791)
        n = (n ^ (n >> 13)) * 1274126177 & 0xFFFFFFFF
        return (n & 0xFFFF) / 32767.5 - 1.0

    def __call__(self, x, z):
        u, v = x / self.cell, z / self.cell
        i, j = math.floor(u), math.floor(v)
        fu, fv = u - i, v - j
        su, sv = fu * fu * (3 - 2 * fu), fv * fv * (3 - 2 * fv)
        a = self.lattice(i, j) + su * (self.lattice(i + 1, j) - self.lattice(i, j))
        b = self.lattice(i, j + 1) + su * (self.lattice(i + 1, j + 1) - self.lattice(i, j + 1))
        return a + sv * (b - a)


def rough():
    side, cells = 240.0, 24
    # Fractal noise: octaves from 64 m to 2 m, each half the last's wavelength and half its
    # amplitude.
    octaves = [(ValueNoise(7 + k, 64.0 / 2 ** k), 3.0 * 0.5 ** k) for k in range(6)]

    def cliff(x, z):
        # Terraces along z = 80 and z = 160 (1.5 m and 3.5 m high), and a 1 m step along x = 120,
        # each with a ramp 12 m wide through it.
        h = 0.0
        for z0, rise, ramp_x in ((80.0, 1.5, 60.0), (160.0, 3.5, 180.0)):
            if abs(x - ramp_x) < 6.0:
                h += rise * min(1.0, max(0.0, (z - z0 + 15.0) / 30.0))
            elif z >= z0:
                h += rise
        if abs(z - 120.0) < 6.0:
            h += min(1.0, max(0.0, (x - 110.0) / 20.0))
        elif x >= 120.0:
            h += 1.0
        return h

    def washboard(x, z):
        # Corrugations 0.1 m high every 2.5 m across x = 30-90, z = 100-140.
        if 30.0 <= x <= 90.0 and 100.0 <= z <= 140.0:
            return 0.1 * math.sin(2 * math.pi * x / 2.5)
        return 0.0

    potholes = [(150.0, 40.0, 1.5, 0.4), (100.0, 110.0, 1.0, 0.3), (200.0, 120.0, 2.0, 0.5),
                (60.0, 200.0, 1.2, 0.35), (130.0, 150.0, 1.5, 0.45)]

    def pothole(x, z):
        h = 0.0
        for px, pz, r, depth in potholes:
            d = math.hypot(x - px, z - pz)
            if d < r:
                h -= depth * math.cos(0.5 * math.pi * d / r)
        return h

    def h(x, z):
        noise = sum(a * n(x, z) for n, a in octaves)
        return noise - 1.5 + cliff(x, z) + washboard(x, z) + pothole(x, z)

    inner = lambda i, j: (j == 12 and 3 <= i <= 9) or (i == 16 and 4 <= j <= 10)
    write_walled_world("rough", cells, cells, side / cells, inner, h, (25.0, 25.0), (215.0, 215.0))


if __name__ == "__main__":
    terrain_a_hills()
    rough()
    limits()
