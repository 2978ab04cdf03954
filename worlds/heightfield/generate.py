#!/usr/bin/env python3
"""Writes the synthetic heightfield worlds of this directory (run from anywhere):

- terrainA_hills: the course's terrain A over rolling hills (0-7 m, grades up to about 0.4),
  its walls standing on them.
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

    trav = [[0.0] * z_cells for _ in range(x_cells)]
    for i in range(x_cells):
        for j in range(z_cells):
            border = i in (0, x_cells - 1) or j in (0, z_cells - 1)
            lanes = 4 <= i <= 14 and j == 5  # the wall between the lanes, x 40-150, z 50-60
            trav[i][j] = 1.0 if border or lanes else 0.0
    write_grid("limits.txt", samples(0, x_cells * cell, 1.0), samples(0, z_cells * cell, 1.0), h)
    world = {"x_low": 0.0, "x_high": x_cells * cell, "x_N": x_cells,
             "z_low": 0.0, "z_high": z_cells * cell, "z_N": z_cells,
             "traversability": trav,
             "start_pos": {"x": 20.0, "y": 0.0, "z": 30.0},
             "goal_pos": {"x": 260.0, "y": 0.0, "z": 30.0},
             "heightfield": {"file": "limits.txt"}}
    with open(os.path.join(HERE, "limits.json"), "w") as f:
        json.dump(world, f)


if __name__ == "__main__":
    terrain_a_hills()
    limits()
