"""cacn.Advisor: one decision over a picture a host builds (BlueSky's plugin, a live feed)."""

import pytest

import cacn


def head_on(gap):
    return [
        {"pos": (0.0, 0.0, 100.0), "vel": (10.0, 0.0, 0.0)},
        {"pos": (gap, 0.0, 100.0), "vel": (-10.0, 0.0, 0.0)},
    ]


def test_an_alerting_pair_gets_a_vertical_command():
    adv = cacn.Advisor("contraction", seed=1)
    assert adv.method == "contraction" and adv.params["separation_m"] == 35.0
    far = adv.decide(0.0, head_on(5000.0))
    assert far.commands == [] and far.alerts == []
    near = adv.decide(10.0, head_on(900.0))
    assert near.alerts == [(0, 1)]
    assert len(near.commands) == 1 and len(near.key_nodes) == 1
    k, c = near.commands[0]
    assert k == near.key_nodes[0]
    assert c.sense in ("climb", "descend") and c.issued_at == 10.0
    assert abs(c.target_z - 100.0) >= 35.0
    # The command in force, given back as intent, is kept: no new command.
    tracks = head_on(880.0)
    tracks[k].update(mode="avoid", command=c)
    again = adv.decide(11.0, tracks)
    assert all(j != k or d.target_z == pytest.approx(c.target_z, abs=1.0) for j, d in again.commands)


def test_non_cooperative_traffic_is_avoided_not_commanded():
    adv = cacn.Advisor("contraction")
    tracks = head_on(900.0)
    tracks[1]["cooperative"] = False
    advice = adv.decide(0.0, tracks)
    assert [k for k, _ in advice.commands] == [0]


def test_parameters_and_tracks_are_checked():
    assert cacn.Advisor("mvp", separation_m=50.0).params["separation_m"] == 50.0
    with pytest.raises(ValueError, match="unknown method"):
        cacn.Advisor("spiral")
    with pytest.raises(cacn.ScenarioError, match="params.step_s"):
        cacn.Advisor(step_s=-1.0)
    with pytest.raises(cacn.ScenarioError, match="unknown field"):
        cacn.Advisor(speed=3.0)
    adv = cacn.Advisor()
    with pytest.raises(ValueError, match=r"tracks\[0\]: needs \"vel\""):
        adv.decide(0.0, [{"pos": (0, 0, 0)}])
    with pytest.raises(ValueError, match="needs the command in force"):
        adv.decide(0.0, [{"pos": (0, 0, 0), "vel": (1, 0, 0), "mode": "avoid"}])
    with pytest.raises(TypeError, match="expected a dict"):
        adv.decide(0.0, [(0, 0, 0)])
