"""Plots of a race with matplotlib: speed over time, and the trajectory over the map."""
import matplotlib

if matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo"):
    try:
        import matplotlib.pyplot as _probe  # noqa: F401  (an interactive backend that works)
    except Exception:  # pragma: no cover - no display
        matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle, Rectangle

__all__ = ["speed", "trajectory", "lap_times"]


def _finish(fig, path):
    if path is not None:
        fig.savefig(str(path), dpi=120)
        plt.close(fig)
    return fig


def speed(result, path=None):
    """Speed (3D norm of the velocity, m/s) over time, with the collisions marked; saved as PNG
    when `path` is given. Returns the figure."""
    t = result.trajectory
    v = np.sqrt(t["vx"] ** 2 + t["vy"] ** 2 + t["vz"] ** 2)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(t["t"], v, color="tab:blue", lw=1.2)
    hits = np.nonzero(np.diff(t["collisions"]) > 0)[0] + 1
    if hits.size:
        ax.plot(t["t"][hits], v[hits], "x", color="magenta", ms=8, mew=2, label="collision")
        ax.legend(loc="lower right")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("speed [m/s]")
    ax.set_title("%s %s: %s" % (result.world, result.racer,
                                "%.2f s" % result.race_time_s if result.finished else "did not finish"))
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return _finish(fig, path)


def trajectory(result, world, path=None):
    """Top view like the snapshot: walls, start and goal (with its tolerance circle), planned path,
    the driven trajectory coloured by speed, collisions; saved as PNG when `path` is given."""
    x0, x1, z0, z1 = world.bounds_m
    fig, ax = plt.subplots(figsize=(7, 7 * (z1 - z0) / max(x1 - x0, 1e-9) + 0.6))
    for xa, za, xb, zb in world.walls_m:
        ax.add_patch(Rectangle((xa, za), xb - xa, zb - za, color="#4c4e57"))
    plan = result.plan["path"]
    if len(plan):
        ax.plot(plan[:, 0], plan[:, 1], color="tab:blue", lw=1, label="planned path")
    t = result.trajectory
    pts = np.column_stack([t["x"], t["z"]])
    v = np.sqrt(t["vx"] ** 2 + t["vz"] ** 2)
    segs = np.stack([pts[:-1], pts[1:]], axis=1)
    lines = LineCollection(segs, cmap="turbo", lw=2.5)
    lines.set_array(v[1:])
    ax.add_collection(lines)
    fig.colorbar(lines, ax=ax, label="speed [m/s]", shrink=0.8)
    hits = np.nonzero(np.diff(t["collisions"]) > 0)[0] + 1
    if hits.size:
        ax.plot(t["x"][hits], t["z"][hits], "x", color="magenta", ms=10, mew=2.5, label="collision")
    start, goal = world.start_m, world.goal_m
    ax.plot(start[0], start[2], "o", color="tab:green", ms=8, label="start")
    ax.plot(goal[0], goal[2], "o", color="tab:red", ms=7, label="goal")
    ax.add_patch(Circle((goal[0], goal[2]), world.goal_tolerance_m, fill=False, color="tab:red", lw=1.5))
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title("%s %s: %s, %d collisions" % (result.world, result.racer,
                                               "%.2f s" % result.race_time_s if result.finished else "DNF",
                                               result.collisions))
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return _finish(fig, path)


def lap_times(db, path=None, commit=None):
    """Box plots of the finished races' lap times per world group (a file, or a MovingAI query
    set's map) and racer with its options, at `commit` (default: the last one merged), from a
    lap-time database of `vehsim db merge`: the chart of `vehsim db report`'s laptimes.png, drawn
    with matplotlib. Saved as PNG when `path` is given. Returns the figure."""
    import sqlite3

    con = sqlite3.connect("file:%s?mode=ro" % db, uri=True)
    try:
        if commit is None:
            row = con.execute("SELECT git_commit FROM runs ORDER BY id DESC LIMIT 1").fetchone()
            if row is None:
                raise ValueError("%s: the database holds no runs" % db)
            commit = row[0]
        rows = con.execute("SELECT world, racer, options, race_time_s FROM runs WHERE git_commit = ? AND finished = 1 "
                           "ORDER BY world, racer, options", (commit,)).fetchall()
    finally:
        con.close()
    groups = {}
    for world, racer, options, time_s in rows:
        label = "%s\n%s%s" % (world.split("#")[0].rsplit("/", 1)[-1].rsplit(".", 1)[0], racer,
                              "" if options in ("{}", None) else " " + options)
        groups.setdefault(label, []).append(time_s)
    labels = list(groups)
    fig, ax = plt.subplots(figsize=(max(6, 0.9 * len(labels) + 2), 4.5))
    if labels:
        ax.boxplot([groups[k] for k in labels], labels=labels, showfliers=True)
    ax.set_ylabel("lap time [s]")
    ax.set_title("lap times at %s (%d finished races)" % (commit, len(rows)))
    ax.grid(axis="y", alpha=0.3)
    plt.setp(ax.get_xticklabels(), fontsize=8)
    fig.tight_layout()
    return _finish(fig, path)
