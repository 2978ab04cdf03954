#!/usr/bin/env python3
"""Races the drone and the car on the five course terrains, prints the times beside the course's
best, and plots them (race_times.png), with a speed plot and a map of one race.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/race_all.py [OUTPUT_DIR]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import vehsim
import vehsim.plot

ROOT = pathlib.Path(__file__).resolve().parents[2]
COURSE_BEST = {"drone": [36.56, 66.36, 10.0, 30.35, 37.43], "car": [25.01, 52.1, 7.3, 28.1, 28.2]}


def main(out):
    out.mkdir(parents=True, exist_ok=True)
    letters = "ABCDE"
    worlds = {t: vehsim.World.load(str(ROOT / "worlds" / "dd2438" / ("terrain%s.json" % t))) for t in letters}
    times = {}
    for vehicle in ("drone", "car"):
        results = [vehsim.race(worlds[t], vehicle=vehicle) for t in letters]
        times[vehicle] = [r.race_time_s for r in results]
        for t, r in zip(letters, results):
            print("%s %-5s %6.2f s  %d collisions  (course best %.2f s)" %
                  (t, vehicle, r.race_time_s, r.collisions, COURSE_BEST[vehicle][letters.index(t)]))
        vehsim.plot.speed(results[0], out / ("speed_A_%s.png" % vehicle))
        vehsim.plot.trajectory(results[0], worlds["A"], out / ("map_A_%s.png" % vehicle))
    fig, ax = plt.subplots(figsize=(8, 4))
    x = np.arange(len(letters))
    for k, vehicle in enumerate(("drone", "car")):
        ax.bar(x + (k - 0.5) * 0.38, times[vehicle], 0.36, label="vehsim " + vehicle)
        ax.plot(x + (k - 0.5) * 0.38, COURSE_BEST[vehicle], "k_", ms=18, mew=2)
    ax.set_xticks(x, ["terrain " + t for t in letters])
    ax.set_ylabel("race time [s]")
    ax.set_title("vehsim's built-in racers (bars) against the course's best (black marks)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out / "race_times.png", dpi=120)
    print("wrote", out / "race_times.png")


if __name__ == "__main__":
    main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "race_plots"))
