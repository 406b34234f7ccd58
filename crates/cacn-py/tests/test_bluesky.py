"""The CN method inside BlueSky: the plugin installs, loads, and resolves a head-on and a
crossing encounter with RESO CACN and no loss of separation, where RESO OFF loses it."""

import ast
import subprocess
import sys

import pytest

pytest.importorskip("bluesky")

from cacn import bluesky as cb  # noqa: E402

HEAD_ON = """# two airliners head-on at FL100, 41 km apart
00:00:00.00>ZONER 5
00:00:00.00>ZONEDH 1000
00:00:00.00>DTLOOK 300
00:00:00.00>CRE HO1,B738,52.0,4.0,90,FL100,250
00:00:00.00>CRE HO2,B738,52.0,4.6,270,FL100,250
"""

# Both 20.5 km from the crossing point (52.0 N, 4.3 E) at the same speed: they meet there.
CROSSING = """# two airliners crossing at right angles at FL100
00:00:00.00>ZONER 5
00:00:00.00>ZONEDH 1000
00:00:00.00>DTLOOK 300
00:00:00.00>CRE CR1,B738,52.0,4.0,90,FL100,250
00:00:00.00>CRE CR2,B738,51.8156,4.3,0,FL100,250
"""


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory):
    d = tmp_path_factory.mktemp("scn")
    (d / "head-on.scn").write_text(HEAD_ON)
    (d / "crossing.scn").write_text(CROSSING)
    return d


def test_install_writes_a_plugin_bluesky_finds(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "cacn.bluesky", "install", "--workdir", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    path = tmp_path / "plugins" / cb.PLUGIN_FILE
    assert path.is_file() and str(path) in out.stdout
    # What BlueSky's plugin finder reads: init_plugin returning a dict naming the plugin.
    tree = ast.parse(path.read_text())
    init = [f for f in tree.body if isinstance(f, ast.FunctionDef) and f.name == "init_plugin"]
    assert init
    assert "'CACN'" in ast.unparse(init[0]) or '"CACN"' in ast.unparse(init[0])
    assert cb.install(tmp_path) == path  # the same file again: fine
    path.write_text("# someone else's\n")
    again = subprocess.run(
        [sys.executable, "-m", "cacn.bluesky", "install", "--workdir", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert again.returncode == 2 and "--force" in again.stderr
    assert cb.install(tmp_path, force=True) == path


def test_scenario_lines_leave_out_the_method_choice(scenarios):
    cmds = cb.scenario_commands(scenarios / "head-on.scn")
    assert cmds[0] == (0.0, "ZONER 5") and len(cmds) == 5
    other = scenarios / "asas.scn"
    other.write_text("00:00:00.00>ASAS ON\n00:00:00.00>RESO MVP\n00:01:30.50>ECHO hi\n")
    assert cb.scenario_commands(other) == [(90.5, "ECHO hi")]


@pytest.mark.parametrize("name", ["head-on", "crossing"])
def test_reso_cacn_keeps_separation(scenarios, name):
    path = scenarios / f"{name}.scn"
    off = cb.fly(path, "OFF", duration_s=400)
    assert off["los_pairs"], "the encounter must lose separation without resolution"
    cn = cb.fly(path, "CACN", duration_s=400)
    assert cn["reso"] == "CACN" and cn["aircraft"] == 2
    assert cn["conflict_pairs"] == 1
    assert cn["los_pairs"] == []
    assert cn["min_ratio"] > 1.0
    # Resolved vertically: the closest approach is level with at least the protected height.
    assert cn["max_altitude_change_m"] > 100.0
    assert cn["closest"]["v_m"] >= 304.8 or cn["closest"]["h_m"] >= 9260.0
