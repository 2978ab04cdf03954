"""vehsim.Env: the course's exact drone model step by step, clipping, ranges, determinism, and the
example controllers written against it."""
import importlib.util
import math
import os
import pathlib

import numpy as np
import pytest

import vehsim

SOURCE = pathlib.Path(os.environ.get("VEHSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def open_map(tmp_path, cells=8, cell_m=50.0, start=(20, 200), goal=(380, 200), tolerance=10):
    m = tmp_path / "open.map"
    m.write_text("type octile\nheight %d\nwidth %d\nmap\n" % (cells, cells) + "\n".join(["." * cells] * cells) + "\n")
    return vehsim.World.load(str(m), cell_size=cell_m, start=start, goal=goal, goal_tolerance=tolerance)


def test_spaces_describe_observations_and_actions(terrain):
    drone = vehsim.Env(terrain("C"))
    assert drone.action_space.shape == (2,) and drone.action_space.high[0] == 15
    car = vehsim.Env(terrain("C"), vehicle="car")
    assert list(car.action_space.low) == [-1, 0, -1, 0] and list(car.action_space.high) == [1, 1, 0, 1]
    obs, info = car.reset()
    for key, space in car.observation_space.items():
        assert np.shape(obs[key]) == space.shape, key
    assert info["plan"]["path"].shape[1] == 2 and not info["finished"]


def test_full_acceleration_flight_is_the_course_model_step_by_step(tmp_path):
    # Straight along +x from rest at full acceleration: v_k = min(15, 0.3 k), x_k = x_{k-1} + v_k dt.
    world = open_map(tmp_path)
    env = vehsim.Env(world)
    obs, _ = env.reset()
    x, v, dt = obs["position_m"][0], 0.0, 0.02
    altitude = obs["position_m"][1] - world.goal_m[1]
    reach = math.sqrt(world.goal_tolerance_m ** 2 - altitude ** 2)
    for k in range(1, 2000):
        v = min(15.0, v + 15.0 * dt)
        x += v * dt
        obs, reward, terminated, truncated, info = env.step([40.0, 0.0])  # clipped to 15
        assert obs["position_m"][0] == pytest.approx(x, abs=1e-9), k
        assert obs["velocity_mps"][0] == pytest.approx(v, abs=1e-12), k
        assert obs["position_m"][2] == pytest.approx(200.0, abs=1e-12)
        assert reward == pytest.approx(reward)  # finite
        expect_done = abs(world.goal_m[0] - x) < reach
        assert terminated == expect_done, k
        if terminated:
            break
    assert info["finished"] and obs["time_s"] == pytest.approx(k * dt)
    with pytest.raises(ValueError):
        env.step([0.0, 0.0])  # the episode is over


def test_actions_of_the_wrong_shape_or_not_finite_are_refused(terrain):
    env = vehsim.Env(terrain("C"))
    env.reset()
    for bad in ([1.0], [1.0, 2.0, 3.0], [float("nan"), 0.0]):
        with pytest.raises(ValueError):
            env.step(bad)
    car = vehsim.Env(terrain("C"), vehicle="car")
    with pytest.raises(ValueError):
        car.step([0, 0, 0, 0])  # before reset
    car.reset()
    with pytest.raises(ValueError):
        car.step([0.0, 1.0])


def test_car_actions_are_clipped_to_the_course_ranges(terrain):
    a, b = vehsim.Env(terrain("C"), vehicle="car"), vehsim.Env(terrain("C"), vehicle="car")
    a.reset()
    b.reset()
    for _ in range(150):
        oa = a.step([5.0, 3.0, 0.5, -2.0])[0]
        ob = b.step([1.0, 1.0, 0.0, 0.0])[0]
    assert np.array_equal(oa["position_m"], ob["position_m"])
    assert oa["steering"] == 1.0


def test_reset_with_the_same_seed_replays_bit_for_bit(terrain):
    env = vehsim.Env(terrain("A"), seed=2)

    def episode(seed):
        obs, info = env.reset(seed=seed)
        for k in range(300):
            obs = env.step([math.cos(0.01 * k) * 15, math.sin(0.01 * k) * 15])[0]
        return info["plan"]["path"], env.result().trajectory_hash

    path1, h1 = episode(4)
    path2, h2 = episode(4)
    path3, _ = episode(5)
    assert h1 == h2 and np.array_equal(path1, path2)
    assert not np.array_equal(path1, path3)


def _example(name):
    spec = importlib.util.spec_from_file_location(name, SOURCE / "examples" / "python" / (name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_python_pd_drone_finishes_terrain_a_without_collisions(terrain):
    r = _example("pd_drone").fly(terrain("A"))
    assert r.finished and r.collisions == 0, r
    assert r.race_time_s < 40


def test_the_python_pure_pursuit_car_finishes_terrain_a_without_collisions(terrain):
    r = _example("pure_pursuit_car").drive(terrain("A"))
    assert r.finished and r.collisions == 0, r


def test_over_a_heightfield_the_drone_takes_three_axes(source_dir):
    env = vehsim.Env(vehsim.World.load(str(source_dir / "worlds/heightfield/wm_hills.json")))
    assert env.action_space.shape == (3,)
    obs, _ = env.reset()
    y0 = obs["position_m"][1]
    for _ in range(50):  # 1 s at 5 m/s^2 up: 2.5 m
        obs = env.step([0.0, 5.0, 0.0])[0]
    assert obs["position_m"][1] == pytest.approx(y0 + 0.5 * 5.0 * 1.0 ** 2, abs=0.06)


def test_huge_finite_actions_clip_to_the_course_limit(terrain):
    import numpy as np

    import vehsim

    for action in ([1e155, 1e155], [1e308, 0.0], [-1e308, 1e308]):
        env = vehsim.Env(terrain("C"))
        env.reset()
        obs, *_ = env.step(action)
        v = np.asarray(obs["velocity_mps"])
        assert abs(np.hypot(v[0], v[2]) - 15.0 * 0.02) < 1e-9, (action, v)


def test_threads_stepping_one_env_are_refused_not_corrupted(terrain):
    import threading

    import vehsim

    env = vehsim.Env(terrain("C"))
    env.reset()
    counts = {"ok": 0, "busy": 0}
    lock = threading.Lock()

    def stepper():
        for _ in range(300):
            try:
                env.step([1.0, 1.0])
                with lock:
                    counts["ok"] += 1
            except RuntimeError as e:
                assert "another thread" in str(e)
                with lock:
                    counts["busy"] += 1
            except ValueError:  # the episode ended
                return

    threads = [threading.Thread(target=stepper) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    result = env.result()
    assert len(result.trajectory["t"]) == counts["ok"] + 1  # the release, then every step that ran
