"""The docs say what the code and the lap-time baseline say: the README's results table, its two
commands and links, the layer table of docs/architecture.md."""
import json
import os
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(os.environ.get("VEHSIM_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CHECK_LAYERS = ROOT / "tests" / "docs" / "check_layers.py"
README = ROOT / "README.md"


def run_check(root):
    return subprocess.run([sys.executable, str(CHECK_LAYERS), str(root)], capture_output=True, text=True)


def results_rows():
    """The README's results table as dicts, by its column names."""
    lines = README.read_text(encoding="utf-8").splitlines()
    start = lines.index("## Results")
    table = []
    for line in lines[start + 1:]:
        if line.startswith("## "):
            break
        if line.startswith("|"):
            table.append([c.strip().strip("*") for c in line.strip().strip("|").split("|")])
    header, rows = table[0], [r for r in table[2:]]
    return [dict(zip(header, r)) for r in rows]


def test_the_source_tree_keeps_its_layers():
    r = run_check(ROOT)
    assert r.returncode == 0, r.stdout + r.stderr


@pytest.mark.parametrize("folder,include", [("planners", "vehsim/sim/racer.hpp"), ("render", "vehsim/sim/simulation.hpp"),
                                            ("worlds", "btBulletDynamicsCommon.h"), ("sim", "vehsim/racers/builtin.hpp")])
def test_an_include_against_the_layers_fails_the_check(tmp_path, folder, include):
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "architecture.md").write_text((ROOT / "docs" / "architecture.md").read_text())
    for line in (ROOT / "docs" / "architecture.md").read_text().splitlines():
        m = re.match(r"\| `([a-z_]+)/`", line)
        if m:
            (tmp_path / m.group(1) / "src").mkdir(parents=True, exist_ok=True)
    (tmp_path / folder / "src" / "planted.cpp").write_text(f'#include "{include}"\nint x;\n')
    r = run_check(tmp_path)
    assert r.returncode == 1
    assert f"{folder}/src/planted.cpp: includes {include}" in r.stdout


def test_the_readme_results_table_is_the_lap_time_baseline():
    baseline = json.loads((ROOT / "tests" / "regression" / "laptimes.json").read_text())["runs"]
    by_key = {(r["world"], r["racer"]): r for r in baseline if r["seed"] == 1}
    rows = results_rows()
    assert {(r["world"], r["vehicle"]) for r in rows} >= {(f"terrain{t}", v) for t in "ABCDE" for v in ("drone", "car")}
    for row in rows:
        run = by_key[(row["world"], row["vehicle"])]
        assert run["finished"] and run["collisions"] == 0
        assert row["race time s"] == f"{run['race_time_s']:.2f}", row
        time = float(row["race time s"])
        if row["course best s"] not in ("", "–", "-"):
            assert row["race / best"] == f"{time / float(row['course best s']):.3f}", row
        assert row["lower bound s"] == computed_bound(row["world"], row["vehicle"]), row
        if row["lower bound s"] not in ("", "–", "-"):
            bound = float(row["lower bound s"])
            assert bound <= time, row
            assert row["race / bound"] == f"{time / bound:.3f}", row


def computed_bound(world, vehicle):
    """What `vehsim bound` prints for the world (a course terrain, a heightfield world or a
    circuit) and vehicle, as the README writes it: seconds to two places, or "–" for none."""
    folder = next(f for f in ("dd2438", "heightfield", "circuits") if (ROOT / "worlds" / f / f"{world}.json").exists())
    out = subprocess.run([os.environ["VEHSIM_BIN"], "bound", "--world", str(ROOT / "worlds" / folder / f"{world}.json"),
                          "--vehicle", vehicle], capture_output=True, text=True, check=True).stdout
    m = re.search(r"lower bound ([0-9.]+) s", out)
    return m.group(1) if m else "–"


def test_the_readme_opens_with_the_two_commands():
    text = README.read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 200
    first_block = re.search(r"```[a-z]*\n(.*?)```", text, re.S).group(1).strip().splitlines()
    assert first_block[0].startswith("bash .ci/install-deps && cmake --workflow --preset release")
    assert first_block[1] == "bash .ci/install-deps && cmake --workflow --preset test"
    ci = (ROOT / ".ci" / "run").read_text()
    assert "cmake --workflow --preset test" in ci


def test_every_docs_page_is_linked_from_the_readme_and_every_link_resolves():
    text = README.read_text(encoding="utf-8")
    linked = {(ROOT / m).resolve() for m in re.findall(r"\]\(((?:docs|bench)/[^)#]+)", text)}
    pages = {p.resolve() for p in (ROOT / "docs").glob("*.md")} | {p.resolve() for p in (ROOT / "docs").glob("design/*.md")}
    assert not pages - linked, sorted(str(p.relative_to(ROOT)) for p in pages - linked)
    for page in [README, *(ROOT / "docs").rglob("*.md")]:
        for target in re.findall(r"\]\(([^)#\s]+)", page.read_text(encoding="utf-8")):
            if re.match(r"[a-z]+:", target):
                continue
            assert (page.parent / target).exists(), f"{page.relative_to(ROOT)} links {target}, which does not exist"
