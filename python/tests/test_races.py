"""vehsim.race and vehsim.World from Python: the command line's numbers, its errors, plots."""
import json
import math
import os
import subprocess

import numpy as np
import pytest

import vehsim
import vehsim.plot


def cli(*args):
    out = subprocess.run([os.environ["VEHSIM_BIN"], *args], capture_output=True, text=True)
    return out.returncode, out.stdout, out.stderr


def test_import_lists_the_built_in_racers():
    names = [r[0] for r in vehsim.racers()]
    assert "drone" in names and "car" in names


@pytest.mark.parametrize("vehicle,seed", [("drone", 1), ("drone", 3), ("car", 1)])
def test_race_equals_the_command_line(terrain, source_dir, vehicle, seed):
    world = terrain("C")
    r = vehsim.race(world, vehicle=vehicle, seed=seed)
    code, out, err = cli("run", "--world", str(source_dir / "worlds/dd2438/terrainC.json"), "--vehicle", vehicle,
                         "--seed", str(seed), "--json")
    assert code == 0, err
    summary = json.loads(out)
    assert r.trajectory_hash == summary["trajectory_hash"]
    for key, value in summary.items():
        if key != "planning_time_s":
            assert r.summary[key] == value, key
            assert getattr(r, key) == value
    assert r.finished and r.collisions == 0


def test_trajectory_columns_are_those_of_the_csv(terrain, tmp_path):
    r = vehsim.race(terrain("C"))
    r.write(tmp_path)
    rows = np.loadtxt(tmp_path / "trajectory.csv", delimiter=",", skiprows=1)
    header = (tmp_path / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert list(r.trajectory) == header
    for c, name in enumerate(header):
        assert np.allclose(r.trajectory[name], rows[:, c], rtol=0, atol=1e-12 if name != "t" else 5e-3), name
    assert r.trajectory["t"].shape == (r.steps + 1,)
    assert r.plan["path"].shape[1] == 2
    assert r.plan["trajectory"].shape[1] == len(r.plan["trajectory_columns"])


def test_bad_inputs_raise_value_error_with_the_cli_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"x_low": 0, "x_high": 10, "x_N": 1, "z_low": 0, "z_high": 10, "z_N": 1, '
                   '"traversability": [[0, 0]], "start_pos": {"x": 1, "y": 0, "z": 1}, '
                   '"goal_pos": {"x": 9, "y": 0, "z": 9}}')
    with pytest.raises(ValueError) as e:
        vehsim.World.load(str(bad))
    code, _, err = cli("run", "--world", str(bad))
    assert code == 2
    assert str(e.value) in err
    assert "traversability[0]" in str(e.value)
    with pytest.raises(vehsim.InputError):
        vehsim.World.load(str(tmp_path / "missing.json"))



def test_unknown_racer_is_a_value_error(terrain):
    with pytest.raises(ValueError, match="unknown racer 'nobody'"):
        vehsim.race(terrain("C"), racer="nobody")


def test_movingai_maps_take_cell_size_start_goal_and_tolerance(source_dir, tmp_path):
    m = tmp_path / "open.map"
    m.write_text("type octile\nheight 8\nwidth 8\nmap\n" + "\n".join(["." * 8] * 8) + "\n")
    w = vehsim.World.load(str(m), cell_size=10, start=(15, 15), goal=(65, 65), goal_tolerance=4)
    assert w.bounds_m == (0.0, 80.0, 0.0, 80.0)
    assert w.goal_tolerance_m == 4
    r = vehsim.race(w)
    assert r.finished and r.collisions == 0


def test_a_python_controller_races_the_plan(terrain):
    world = terrain("C")

    def hold_still(obs):
        return [0.0, 0.0]

    r = vehsim.race(world, controller=hold_still)
    assert r.racer == "python:drone"
    assert not r.finished and r.race_time_s == 150.0


def test_plots_and_snapshot_write_pngs(terrain, tmp_path):
    world = terrain("C")
    r = vehsim.race(world)
    vehsim.plot.speed(r, tmp_path / "speed.png")
    vehsim.plot.trajectory(r, world, tmp_path / "map.png")
    r.snapshot(tmp_path / "snap.png", view="oblique", size=(400, 300))
    for name in ("speed.png", "map.png", "snap.png"):
        data = (tmp_path / name).read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 2000, name
    with pytest.raises(ValueError):
        r.snapshot(tmp_path / "x.png", view="sideways")


def test_a_result_writes_a_video_and_refuses_bad_options(terrain, tmp_path):
    r = vehsim.race(terrain("C"))
    r.video(tmp_path / "c.mp4", view="chase", size=(320, 180), fps=10, speed=2)
    data = (tmp_path / "c.mp4").read_bytes()
    assert data[4:8] == b"ftyp" and len(data) > 2000
    out = subprocess.run(["ffprobe", "-v", "error", "-count_packets", "-show_entries", "stream=nb_read_packets",
                          "-of", "default=nw=1:nk=1", str(tmp_path / "c.mp4")], capture_output=True, text=True)
    assert abs(int(out.stdout) - math.ceil(r.race_time_s * 10 / 2)) <= 1
    for bad in (dict(view="sideways"), dict(fps=0), dict(size=(321, 180))):
        with pytest.raises(ValueError):
            r.video(tmp_path / "x.mp4", **bad)
    with pytest.raises(ValueError, match=".mp4"):
        r.video(tmp_path / "x.avi")
    assert not (tmp_path / "x.mp4").exists() and not (tmp_path / "x.avi").exists()


def test_a_python_controller_has_lap_time_baselines(terrain, source_dir, tmp_path):
    import vehsim.regression as reg

    def tracker(gain):
        """A PD controller on the planner's timed trajectory, flown at `gain` of its speed."""

        def race(world, seed):
            _, info = vehsim.Env(world, seed=seed).reset()  # the plan race() will make again
            plan = info["plan"]
            cols = {n: plan["trajectory"][:, k] for k, n in enumerate(plan["trajectory_columns"])}

            def controller(obs):
                t = obs["time_s"] * gain
                p, v = obs["position_m"], obs["velocity_mps"]
                ref = lambda name: np.interp(t, cols["t"], cols[name])
                return [gain ** 2 * ref(acc) + 16 * (ref(pos) - p[i]) + 8 * (gain * ref(vel) - v[i])
                        for pos, vel, acc, i in (("x", "vx", "ax", 0), ("z", "vz", "az", 2))]

            return vehsim.race(world, seed=seed, controller=controller)

        return race

    base = tmp_path / "mine.json"
    first = tracker(0.9)(terrain("C"), 1)
    assert first.finished and first.collisions == 0
    reg.write(base, [first], racer="mine")
    saved = json.loads(base.read_text())
    assert saved["runs"][0]["racer"] == "mine" and saved["runs"][0]["race_time_s"] == first.race_time_s
    worlds = [source_dir / "worlds" / "dd2438"]
    rows, regressions = reg.check(base, tracker(0.9), racer="mine", worlds=worlds)
    assert regressions == 0 and rows[0]["verdict"] == "ok"
    rows, regressions = reg.check(base, tracker(0.7), racer="mine", worlds=worlds)
    assert regressions == 1 and rows[0]["verdict"] == "SLOWER"
    with pytest.raises(ValueError, match="no baseline run of racer 'other'"):
        reg.check(base, tracker(0.9), racer="other", worlds=worlds)


def test_the_submodules_are_there_after_import_vehsim_alone():
    import subprocess
    import sys

    code = "import vehsim, sys; f = vehsim.plot.speed; r = vehsim.regression; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "True"  # loaded by vehsim.plot, on first use
    lazy = "import vehsim, sys; print('matplotlib' in sys.modules)"
    assert subprocess.run([sys.executable, "-c", lazy], capture_output=True, text=True, check=True).stdout.strip() == "False"


def test_options_set_race_options_and_racer_parameters_by_name(terrain):
    import vehsim

    names = [o[0] for o in vehsim.options("car")]
    assert "slow_share" in names and "max_speed_mps" in names
    assert "give_up_s" in [o[0] for o in vehsim.options()]
    short = vehsim.race(terrain("C"), options={"give_up_s": 2.0})
    assert not short.finished and short.race_time_s == 2.0
    plain = vehsim.race(terrain("C"), vehicle="car")
    capped = vehsim.race(terrain("C"), vehicle="car", options={"max_speed_mps": 12})
    assert capped.finished and capped.race_time_s > plain.race_time_s
    with pytest.raises(ValueError, match="no option or parameter of racer 'drone' named 'slow_share'"):
        vehsim.race(terrain("C"), options={"slow_share": 0.5})
    with pytest.raises(ValueError, match="plan_margin_m: expected 0 to 10"):
        vehsim.Env(terrain("C"), options={"plan_margin_m": -1})


def test_a_path_with_a_nul_character_is_refused(source_dir):
    import vehsim

    with pytest.raises(ValueError, match="NUL"):
        vehsim.World.load(str(source_dir / "worlds" / "dd2438" / "terrainC.json") + "\0junk")


def test_seeds_above_2_to_63_are_refused(terrain):
    with pytest.raises(ValueError, match="seed"):
        vehsim.race(terrain("C"), seed=2**63)
    env = vehsim.Env(terrain("C"))
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=2**63)
    assert vehsim.race(terrain("C"), seed=2**63 - 1).finished


def test_a_ghost_replay_of_two_results_is_one_video_on_one_clock(terrain, tmp_path):
    drone, car = vehsim.race(terrain("C")), vehsim.race(terrain("C"), vehicle="car")
    vehsim.replay([drone, car], tmp_path / "ghost.mp4", size=(320, 180), fps=10)
    out = subprocess.run(["ffprobe", "-v", "error", "-count_packets", "-show_entries", "stream=nb_read_packets",
                          "-of", "default=nw=1:nk=1", str(tmp_path / "ghost.mp4")], capture_output=True, text=True)
    assert abs(int(out.stdout) - math.ceil(max(drone.race_time_s, car.race_time_s) * 10)) <= 1
    with pytest.raises(ValueError, match="raced on terrainA"):
        vehsim.replay([drone, vehsim.race(terrain("A"))], tmp_path / "x.mp4")
    assert not (tmp_path / "x.mp4").exists()


def test_a_ros_map_loads_at_its_resolution_or_at_a_cell_size(tmp_path):
    rows = ["#####", "#...#", "#...#", "#####"]
    (tmp_path / "m.pgm").write_bytes(b"P5\n5 4\n255\n" + bytes(0 if c == "#" else 254 for r in rows for c in r))
    (tmp_path / "m.yaml").write_text("image: m.pgm\nresolution: 0.5\norigin: [-1.0, 2.0, 0.0]\nnegate: 0\n"
                                     "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    at_resolution = vehsim.World.load(str(tmp_path / "m.yaml"), start=(0.2, 3.0), goal=(0.6, 3.0))
    assert at_resolution.bounds_m == (-1.0, 1.5, 2.0, 4.0)
    scaled = vehsim.World.load(str(tmp_path / "m.yaml"), cell_size=2.0, start=(0, 10), goal=(2, 10))
    assert scaled.bounds_m == (-4.0, 6.0, 8.0, 16.0)
    with pytest.raises(ValueError, match="a ROS map has no start or goal"):
        vehsim.World.load(str(tmp_path / "m.yaml"))


def test_a_circuit_is_raced_for_its_laps_with_each_lap_on_the_result(source_dir):
    track = str(source_dir / "worlds" / "circuits" / "Norisring.csv")
    w = vehsim.World.load(track, laps=2)
    assert w.name == "Norisring" and w.laps == 2
    r = vehsim.race(w, "car")
    assert r.finished and r.collisions == 0
    assert r.laps == 2 and len(r.lap_times_s) == 2
    assert abs(sum(r.lap_times_s) - r.race_time_s) < 1e-9
    assert r.best_lap_s == min(r.lap_times_s)
    with pytest.raises(vehsim.InputError, match="laps"):
        vehsim.World.load(track, laps=0)
