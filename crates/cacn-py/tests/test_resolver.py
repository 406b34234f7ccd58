"""Resolvers written in Python, in cacn.run and in a batch beside the built-in methods."""

import pytest

import cacn


class ClimbHigherId:
    """Of each pair in traffic alert, the track with the larger id climbs above the other by
    the separation and a margin (again if the command in force is lower: after a return, the
    simulator holds a track that runs back into an alert at its altitude); the other keeps
    its route."""

    name = "climb-higher-id"

    def __init__(self):
        self.pictures = 0

    def resolve(self, picture):
        self.pictures += 1
        s = picture.params["separation_m"]
        out = []
        for i, j in picture.alerts:
            a, b = picture.tracks[i], picture.tracks[j]
            up, other = (a, b) if a.id > b.id else (b, a)
            target = other.pos[2] + 1.2 * s
            if up.command is None or up.command.target_z < target - 1.0:
                out.append((up.index, cacn.VerticalCommand("climb", target, intruder=other.index)))
        return out


HEAD_ON = cacn.generate("head-on")


def test_a_python_resolver_in_run():
    r = ClimbHigherId()
    run = cacn.run(HEAD_ON, resolver=r)
    s = run.summary
    assert s["method"] == "climb-higher-id"
    assert s["los_events"] == 0 and s["maneuvers"] >= 1
    assert r.pictures > 0
    climbs = [e for e in run.events if e["kind"] == "maneuver"]
    assert climbs[0]["uav"] == max(run.ids) and climbs[0]["sense"] == "climb"
    assert cacn.run(HEAD_ON, method="none").summary["los_events"] == 1


def test_picture_holds_the_tracks_and_the_network():
    seen = []

    class Spy:
        def resolve(self, picture):
            seen.append(picture)
            return None

    run = cacn.run(HEAD_ON, resolver=Spy())
    assert run.summary["method"] == "Spy"
    assert run.summary["los_events"] == 1
    first = seen[0]
    assert first.t == 0.0 and len(first) == 2
    t0 = first.tracks[0]
    assert t0.index == 0 and t0.id == run.ids[0] and t0.mode == "cruise"
    assert t0.cooperative and t0.command is None
    assert t0.pos == pytest.approx(HEAD_ON.uavs[0]["start"]) or t0.pos == pytest.approx(
        HEAD_ON.uavs[1]["start"]
    )
    assert len(t0.vel) == 3 and t0.speed_mps == pytest.approx(10.0)
    alerting = [p for p in seen if p.alerts]
    assert alerting and alerting[0].alerts[0] == (0, 1)
    assert alerting[0].edges[0][:2] == (0, 1) and alerting[0].edges[0][2] > 0


def test_commands_by_id_and_dict():
    class ById:
        def resolve(self, picture):
            if not picture.alerts:
                return {}
            return {"B": {"sense": "descend", "target_z": 40.0, "rate_mps": 2.0}}

    run = cacn.run(HEAD_ON, resolver=ById())
    assert run.summary["los_events"] == 0
    m = [e for e in run.events if e["kind"] == "maneuver"]
    assert m and m[0]["uav"] == "B" and m[0]["target_z"] == 40.0


def test_resolver_errors_are_raised():
    class Broken:
        def resolve(self, picture):
            if picture.alerts:
                raise RuntimeError("boom")
            return []

    with pytest.raises(ValueError, match="resolver \"Broken\" failed at t=.*boom") as e:
        cacn.run(HEAD_ON, resolver=Broken())
    assert isinstance(e.value.__cause__, RuntimeError)

    class Bad:
        def resolve(self, picture):
            return [(99, cacn.VerticalCommand("climb", 10.0))] if picture.alerts else None

    with pytest.raises(ValueError, match="the picture has 2 tracks"):
        cacn.run(HEAD_ON, resolver=Bad())
    with pytest.raises(TypeError, match="resolve"):
        cacn.run(HEAD_ON, resolver=object())
    with pytest.raises(ValueError, match="sense"):
        cacn.VerticalCommand("sideways", 10.0)
    with pytest.raises(ValueError, match="rate_mps"):
        cacn.VerticalCommand("climb", 10.0, rate_mps=-1)


def test_a_python_resolver_in_a_batch_beside_built_in_methods():
    rows = cacn.batch(sizes=[6, 8], runs=2, methods=["contraction", ClimbHigherId, "none"], seed=3)
    assert len(rows) == 2 * 2 * 3
    assert [r["method"] for r in rows[:3]] == ["contraction", "climb-higher-id", "none"]
    for k in range(0, len(rows), 3):
        group = rows[k : k + 3]
        assert len({(r["size"], r["run"], r["seed"]) for r in group}) == 1
    mine = [r for r in rows if r["method"] == "climb-higher-id"]
    none = [r for r in rows if r["method"] == "none"]
    assert sum(r["maneuvers"] for r in mine) > 0
    assert sum(r["los_events"] for r in mine) < sum(r["los_events"] for r in none)
    # Built-in rows are those of a batch without the Python resolver.
    builtin = cacn.batch(sizes=[6, 8], runs=2, methods=["contraction", "none"], seed=3)
    assert [r for r in rows if r["method"] != "climb-higher-id"] == builtin
    # An instance is reused for every run, and the rows are the same.
    again = cacn.batch(sizes=[6, 8], runs=2, methods=["contraction", ClimbHigherId(), "none"], seed=3)
    assert again == rows
    with pytest.raises(ValueError, match="given twice"):
        cacn.batch(sizes=[6], runs=1, methods=[ClimbHigherId, ClimbHigherId()])
