#!/usr/bin/env python3
"""Video benchmark: how long `vehsim` takes to render and encode race videos, and its peak memory.

    python3 bench/video.py            (after the README's first command has built build/)

Writes bench/VIDEO.md. Each case is one `vehsim` process, timed and measured (its peak resident
set) by os.wait4. A video's own time is the command's less the same race without the video
(the baseline, measured in the same run); frames per second are the video's frames over it.
"""
import math
import os
import json
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VEHSIM = ROOT / "build" / "bin" / "vehsim"
WORLD = ROOT / "worlds" / "dd2438" / "terrainA.json"
REPEATS = 3  # the fastest of these is reported


def run(args):
    """Wall seconds and peak resident MB of one vehsim command (the fastest of REPEATS)."""
    best = None
    for _ in range(REPEATS):
        start = time.perf_counter()
        proc = subprocess.Popen([str(VEHSIM)] + [str(a) for a in args], stdout=subprocess.DEVNULL,
                                stderr=subprocess.PIPE)
        _, status, usage = os.wait4(proc.pid, 0)
        seconds = time.perf_counter() - start
        err = proc.stderr.read().decode()
        if os.waitstatus_to_exitcode(status) != 0:
            sys.exit("vehsim %s failed: %s" % (" ".join(map(str, args)), err))
        if best is None or seconds < best[0]:
            best = (seconds, usage.ru_maxrss / 1024.0)
    return best


def machine():
    cpu = "unknown CPU"
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            cpu = line.split(":", 1)[1].strip()
            break
    return "%d cores, %s, %s" % (os.cpu_count(), cpu, platform.freedesktop_os_release().get("PRETTY_NAME", "Linux"))


def main():
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        race_s, race_mb = run(["run", "--world", WORLD, "--out", tmp / "r1"])
        for seed in (2, 3):
            run(["run", "--world", WORLD, "--seed", seed, "--out", tmp / ("r%d" % seed)])
        race_time = float(json.loads((tmp / "r1" / "summary.json").read_text())["race_time_s"])
        frames = math.ceil(race_time * 30) + 1
        rows = []
        for view in ("top", "oblique", "chase"):
            s, mb = run(["run", "--world", WORLD, "--out", tmp / "v", "--video", tmp / "a.mp4", "--view", view])
            rows.append(("run --video, %s view" % view, s - race_s, mb))
        s, mb = run(["run", "--world", WORLD, "--out", tmp / "v", "--video", tmp / "a.gif", "--size", "640x360",
                     "--fps", "15", "--speed", "2"])
        rows.append(("run --video a.gif (640x360, 15 fps, speed 2: %d frames)" % (math.ceil(race_time * 7.5) + 1),
                     s - race_s, mb))
        s, mb = run(["replay", tmp / "r1", tmp / "r2", tmp / "r3", "--world", WORLD, "--video", tmp / "g.mp4"])
        rows.append(("replay of 3 runs (seeds 1, 2, 3), top view", s, mb))
    out.append("# vehsim video benchmark")
    out.append("")
    out.append("Machine: %s. Date: %s. Command: `python3 bench/video.py`." % (machine(), time.strftime("%Y-%m-%d")))
    out.append("")
    out.append("The drone's race on terrain A (%.2f s): %d frames at 1280x720 and 30 fps (the defaults), rendered"
               " with OSMesa (llvmpipe) at twice the size and averaged down, encoded as H.264 by libx264."
               " Baseline: the same race without a video, %.2f s and %.0f MB in the same run (the fastest of %d)."
               % (race_time, frames, race_s, race_mb, REPEATS))
    out.append("")
    out.append("| case | video s | frames per second | x real time | peak MB |")
    out.append("|---|---|---|---|---|")
    for name, seconds, mb in rows:
        n = math.ceil(race_time * 7.5) + 1 if name.startswith("run --video a.gif") else frames
        out.append("| %s | %.2f | %.0f | %.1f | %.0f |" % (name, seconds, n / seconds, race_time / seconds, mb))
    (ROOT / "bench" / "VIDEO.md").write_text("\n".join(out) + "\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
