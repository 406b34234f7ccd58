"""`cacn serve` with a real MAVLink peer: the pymavlink fleet of fleet.py on the loopback.

Each test starts `cacn serve` (the release binary, built if missing) on a free port and one or
more fleets, and checks what the fleets report: losses of separation, advisories and their
resends, and what the service counted. Encounters run in real time, several at once.
"""

import json
import os
import pathlib
import random
import re
import signal
import socket
import subprocess
import sys
import threading
import time

import pytest
from pymavlink.dialects.v20 import common as mav2
from pymavlink.dialects.v10 import common as mav1

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parents[2]
FLEET = HERE / "fleet.py"


def cacn():
    path = pathlib.Path(os.environ.get("CACN_BIN", REPO / "target" / "release" / "cacn"))
    if not path.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "cacn-cli"], cwd=REPO, check=True)
    return str(path)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def generate(tmp, family, *opts):
    out = tmp / f"{family}-{abs(hash(opts)) % 10_000}.toml"
    subprocess.run([cacn(), "generate", family, *opts, "--out", str(out)], check=True)
    return out


class Serve:
    """A `cacn serve` process on a free loopback port."""

    def __init__(self, *args, port=None):
        self.port = port or free_port()
        self.args = args
        self.start()

    def start(self):
        self.proc = subprocess.Popen(
            [cacn(), "serve", "--listen", f"127.0.0.1:{self.port}", *self.args],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        line = self.proc.stderr.readline()
        assert "listening on" in line, line

    def stop(self, sig=signal.SIGINT):
        """SIGINT (or `sig`), then the summary it prints, parsed."""
        self.proc.send_signal(sig)
        out, err = self.proc.communicate(timeout=20)
        assert self.proc.returncode == 0, (self.proc.returncode, err)
        return summary(out)

    def kill(self):
        self.proc.kill()
        self.proc.communicate(timeout=10)


def summary(text):
    """The numbers of the summary `cacn serve` prints on stdout."""
    s = {"text": text}
    m = re.search(
        r"tick p50 ([\d.]+) ms, p99 ([\d.]+) ms, max ([\d.]+) ms; longest interval ([\d.]+) ms; "
        r"CPU ([\d.]+) s",
        text,
    )
    assert m, text
    s["p50_ms"], s["p99_ms"], s["max_ms"], s["interval_ms"], s["cpu_s"] = map(float, m.groups())
    m = re.search(r"(\d+) ticks at ([\d.]+) Hz", text)
    s["ticks"] = int(m.group(1))
    for key, pat in {
        "advised": r"(\d+) vehicles advised",
        "vehicles": r"tracks: (\d+) vehicles",
        "advisories": r"(\d+) advisories",
        "late_ticks": r"(\d+) late ticks",
        "sysid_clash": r"(\d+) system-id clashes",
    }.items():
        s[key] = int(re.search(pat, text).group(1))
    refused = re.search(r"refused: (.*)", text).group(1)
    for n, name in re.findall(r"(\d+) ([a-zA-Z ]+?)(?:,|$)", refused):
        s[name.strip().replace(" ", "_")] = int(n)
    m = re.search(r"frames: (\d+) accepted \((\d+) MAVLink 1\)", text)
    s["frames"], s["mavlink1"] = int(m.group(1)), int(m.group(2))
    return s


def fleet(port, scenario, *opts):
    return subprocess.Popen(
        [sys.executable, str(FLEET), "--server", f"127.0.0.1:{port}", "--scenario", str(scenario),
         *opts],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def result(proc, timeout=300):
    out, err = proc.communicate(timeout=timeout)
    assert proc.returncode == 0, err
    return json.loads(out.strip().splitlines()[-1])


def test_head_on_crossing_and_circle_of_8_without_and_with_10_percent_loss(tmp_path):
    """Zero losses of separation in each encounter, no sense reversal in the head-on pair
    (opposite senses when both manoeuvre), every advisory resent each tick, every advised
    vehicle released."""
    encounters = {
        "head-on": generate(tmp_path, "head-on", "--distance-m", "800"),
        "crossing": generate(tmp_path, "crossing", "--distance-m", "450"),
        "circle-8": generate(tmp_path, "circle", "--n", "8", "--radius-m", "450"),
    }
    runs = []
    for name, scenario in encounters.items():
        for loss in ("0", "0.1"):
            srv = Serve("--rate-hz", "10")
            f = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "60",
                      "--loss", loss, "--seed", "7")
            runs.append((name, loss, srv, f))
    for name, loss, srv, f in runs:
        r = result(f)
        s = srv.stop()
        label = f"{name} loss {loss}: {r} {s['text']}"
        keys = ("losses", "min_separation_m", "advised", "released", "max_advisory_gap_s",
                "max_delivered_gap_s", "setpoints", "setpoints_dropped")
        print(json.dumps({"encounter": name, "loss": loss, **{k: r[k] for k in keys},
                          "tick_p99_ms": s["p99_ms"], "interval_ms": s["interval_ms"]}))
        assert r["losses"] == 0, label
        assert r["advised"] >= 1, label
        assert r["bad"] == [], label
        assert r["arrived"] == r["vehicles"], label
        # Resent every tick: no tick without a set-point while an advisory was in force
        # (before the simulated loss, on the service's clock), at 10 Hz.
        assert r["max_advisory_gap_s"] <= s["interval_ms"] / 1000.0 + 0.002, label
        assert s["p99_ms"] < 100.0, label
        assert s["malformed"] == 0 and s["bad_CRC"] == 0, label
        assert r["released"] >= 1, label
        if loss == "0" and name != "circle-8":
            # Back at the route level before the goal (the circle's vehicles may arrive
            # before their release).
            assert r["released"] == r["advised"], label
            assert r["off_route_m"] < 2.0, label
        if name == "head-on":
            # One sense per vehicle, and opposite ones when both manoeuvre (the key node
            # alone may be enough).
            senses = [tuple(v) for v in r["senses"].values()]
            assert senses and all(len(v) == 1 for v in senses), label
            assert len(set(senses)) == len(senses), label


def test_signed_fleet_is_served_and_unsigned_traffic_refused(tmp_path):
    key = "".join(f"{b:02x}" for b in range(32))
    key_file = tmp_path / "key.hex"
    key_file.write_text(key + "\n")
    scenario = generate(tmp_path, "head-on", "--distance-m", "600")
    srv = Serve("--rate-hz", "5", "--signing-key", str(key_file))
    signed = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "40", "--key", key)
    unsigned = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "40",
                     "--first-sysid", "20")
    # A frame signed with another key.
    wrong = mav2.MAVLink(None, srcSystem=30, srcComponent=1)
    wrong.signing.secret_key = bytes(32)
    wrong.signing.sign_outgoing = True
    wrong.signing.link_id = 0
    wrong.signing.timestamp = int((time.time() - 1420070400) * 1e5)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        for i in range(10):
            msg = mav2.MAVLink_heartbeat_message(2, 3, 0, 0, 4, 3)
            s.sendto(msg.pack(wrong), ("127.0.0.1", srv.port))
    r_signed, r_unsigned = result(signed), result(unsigned)
    s = srv.stop()
    assert r_signed["losses"] == 0 and r_signed["advised"] >= 1, (r_signed, s["text"])
    assert r_unsigned["advised"] == 0 and r_unsigned["setpoints"] == 0, r_unsigned
    assert s["unsigned"] > 50, s["text"]
    assert s["bad_signature"] >= 10, s["text"]
    assert s["vehicles"] == 2, s["text"]


def hostile(port, stop, counts):
    """Throws bad traffic at the service until `stop`: junk, wrong checksums, unknown
    messages, truncated frames, MAVLink 1, a vehicle claiming system id 1 from elsewhere,
    repeated and reordered packets, and a flood from one address."""
    rng = random.Random(3)
    target = ("127.0.0.1", port)
    m2 = mav2.MAVLink(None, srcSystem=1, srcComponent=1)
    m1 = mav1.MAVLink(None, srcSystem=77, srcComponent=1)
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as junk, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as flood, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as clash:
        while not stop.is_set():
            junk.sendto(bytes(rng.randrange(256) for _ in range(rng.randrange(1, 300))), target)
            good = mav2.MAVLink_global_position_int_message(
                1000, 474977420 + rng.randrange(1000), 85455940, 588000, 100000, 0, 0, 0, 65535
            ).pack(m2)
            bad_crc = bytearray(good)
            bad_crc[-1] ^= 0xFF
            junk.sendto(bytes(bad_crc), target)
            junk.sendto(good[: len(good) // 2], target)
            unknown = bytearray(good)
            unknown[7:10] = b"\xee\xee\x00"
            junk.sendto(bytes(unknown), target)
            v1 = mav1.MAVLink_heartbeat_message(2, 3, 0, 0, 4, 3).pack(m1)
            junk.sendto(v1, target)
            # System id 1 claimed from another address, 40 km away.
            far = mav2.MAVLink_global_position_int_message(
                1000, 477577420, 85455940, 588000, 100000, 0, 0, 0, 65535
            ).pack(m2)
            clash.sendto(far, target)
            clash.sendto(far, target)  # duplicate
            for _ in range(500):
                flood.sendto(good, target)
            counts["rounds"] += 1
            time.sleep(0.02)


def test_hostile_traffic_is_counted_and_the_encounter_still_resolved(tmp_path):
    scenario = generate(tmp_path, "head-on", "--distance-m", "800")
    srv = Serve("--rate-hz", "10")
    f = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "50", "--first-sysid", "1")
    stop = threading.Event()
    counts = {"rounds": 0}
    t = threading.Thread(target=hostile, args=(srv.port, stop, counts))
    t.start()
    try:
        r = result(f)
    finally:
        stop.set()
        t.join()
    s = srv.stop()
    label = f"{r} {s['text']}"
    assert counts["rounds"] > 100
    assert r["losses"] == 0 and r["advised"] >= 1, label
    assert r["max_advisory_gap_s"] <= s["interval_ms"] / 1000.0 + 0.002, label
    for key in ("malformed", "bad_CRC", "unknown", "flood", "duplicate"):
        assert s[key] > 0, (key, label)
    assert s["mavlink1"] > 0, label
    assert s["sysid_clash"] >= 1, label
    assert s["late_ticks"] <= 0.01 * s["ticks"], label
    assert s["p99_ms"] < 100.0, label


def test_the_service_killed_and_restarted_mid_encounter(tmp_path):
    scenario = generate(tmp_path, "head-on", "--distance-m", "800")
    srv = Serve("--rate-hz", "10")
    f = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "50")
    time.sleep(6.0)  # advisories in force, 14 s before the closest approach
    srv.kill()
    time.sleep(1.0)
    srv.start()
    r = result(f)
    s = srv.stop()
    label = f"{r} {s['text']}"
    assert r["losses"] == 0, label
    # The restarted service took the encounter over.
    assert s["advised"] >= 1 and s["advisories"] > 10, label


def test_a_vehicle_going_silent_coasts_leaves_and_rejoins(tmp_path):
    scenario = generate(tmp_path, "head-on", "--distance-m", "900")
    log = tmp_path / "serve.jsonl"
    srv = Serve("--rate-hz", "5", "--stale-s", "2", "--log", str(log))
    # Vehicle 2 silent from 3 s to 7 s: coasting, then out of the picture, then back well
    # before the closest approach (22 s).
    f = fleet(srv.port, scenario, "--speed-mps", "20", "--duration", "50",
              "--silent", "2:3:7")
    r = result(f)
    s = srv.stop(signal.SIGTERM)
    # Stopped by SIGTERM: one whole line per tick.
    lines = [json.loads(x) for x in log.read_text().splitlines()]
    assert len(lines) == s["ticks"]
    states = []
    for line in lines:
        b = [t for t in line["tracks"] if t["id"].startswith("2@")]
        state = "absent" if not b else ("coasting" if b[0]["coasting"] else "fresh")
        if state == "absent" and not states:
            continue  # before the first report
        if not states or states[-1] != state:
            states.append(state)
    assert states[:4] == ["fresh", "coasting", "absent", "fresh"], states
    assert r["losses"] == 0, (r, s["text"])


@pytest.mark.skipif(os.environ.get("CACN_LOAD_VEHICLES") == "0", reason="load test disabled")
def test_load_1000_vehicles_at_10_hz_with_10_percent_loss(tmp_path):
    """1,000 vehicles at 10 Hz for 60 s with 10 % loss each way: tick p99 below the tick
    (100 ms), and no tick without a resend of an advisory in force."""
    n = int(os.environ.get("CACN_LOAD_VEHICLES", "1000"))
    duration = os.environ.get("CACN_LOAD_SECONDS", "60")
    scenario = generate(tmp_path, "random-airspace", "--n", str(n), "--seed", "5")
    srv = Serve("--rate-hz", "10", "--stale-s", "3")
    f = fleet(srv.port, scenario, "--duration", duration, "--loss", "0.1", "--seed", "11",
              "--report-hz", "10", "--step-s", "0.1")
    r = result(f, timeout=int(float(duration)) + 300)
    s = srv.stop()
    print(json.dumps({"fleet": r, "serve": s["text"]}))
    label = f"{r} {s['text']}"
    assert s["vehicles"] >= 0.95 * n, label
    assert s["p99_ms"] < 100.0, label
    assert r["advised"] > 0, label
    # Before the simulated loss, an advisory in force was sent at every tick (on the
    # service's clock, the set-points' time_boot_ms): no gap longer than the longest time
    # between two ticks, and ticks on time but for the odd one on a loaded machine.
    assert r["max_advisory_gap_s"] <= s["interval_ms"] / 1000.0 + 0.002, label
    assert s["late_ticks"] <= 0.01 * s["ticks"], label
