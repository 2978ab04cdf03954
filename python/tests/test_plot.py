"""vehsim.plot: matplotlib figures of the lap-time database."""
import json
import os
import subprocess

import pytest


@pytest.fixture(scope="module")
def lap_db(tmp_path_factory, source_dir):
    """A database of one small sweep (terrain C, both built-in racers, seeds 1-2), made with the
    command line as a user makes one."""
    d = tmp_path_factory.mktemp("lapdb")
    spec = d / "spec.json"
    spec.write_text(json.dumps({"worlds": [str(source_dir / "worlds" / "dd2438" / "terrainC.json")],
                                "racers": ["drone", "car"], "seeds": ["1-2"]}))
    vehsim_bin = os.environ["VEHSIM_BIN"]
    subprocess.run([vehsim_bin, "sweep", str(spec), "--out", str(d / "r.jsonl"), "--jobs", "2"], check=True,
                   capture_output=True)
    subprocess.run([vehsim_bin, "db", "merge", str(d / "r.jsonl"), "--db", str(d / "db.sqlite")], check=True,
                   capture_output=True)
    return d / "db.sqlite"


def test_lap_times_draws_one_box_per_world_and_racer(lap_db, tmp_path):
    import vehsim

    png = tmp_path / "laptimes.png"
    fig = vehsim.plot.lap_times(str(lap_db), png)
    assert png.stat().st_size > 5000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax = fig.axes[0]
    assert [t.get_text() for t in ax.get_xticklabels()] == ["terrainC\ncar", "terrainC\ndrone"]
    assert "(4 finished races)" in ax.get_title()


def test_lap_times_of_an_unknown_database_is_refused(tmp_path):
    import sqlite3

    import vehsim

    empty = tmp_path / "empty.sqlite"
    sqlite3.connect(empty).execute("CREATE TABLE runs (id INTEGER, git_commit TEXT)").connection.commit()
    with pytest.raises(ValueError, match="holds no runs"):
        vehsim.plot.lap_times(str(empty))
