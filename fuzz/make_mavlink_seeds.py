"""Writes the seeds of the mavlink_datagrams fuzz target (python make_mavlink_seeds.py
seeds/mavlink_datagrams, with pymavlink installed): records [from, len, datagram] of MAVLink 2
(and one MAVLink 1) frames a fleet sends: HEARTBEAT, GLOBAL_POSITION_INT, ADSB_VEHICLE,
unsigned and signed with the target's key (32 bytes of 7)."""
import os, sys
os.environ["MAVLINK20"] = "1"
from pymavlink.dialects.v20 import common as m2

out = sys.argv[1]

class Buf:
    def __init__(self): self.data = b""
    def write(self, b): self.data += b

def link(sysid, signed=False):
    b = Buf()
    mav = m2.MAVLink(b, srcSystem=sysid, srcComponent=1)
    if signed:
        mav.signing.secret_key = bytes([7] * 32)
        mav.signing.link_id = 0
        mav.signing.timestamp = 1_000_000
        mav.signing.sign_outgoing = True
    return mav, b

def frame(mav, b, msg):
    b.data = b""
    mav.send(msg)
    return b.data

def rec(src, tick, data):
    assert len(data) < 256
    return bytes([(src & 7) | (0x80 if tick else 0), len(data)]) + data

def fleet(signed, n=3, steps=6, extra=b""):
    recs = []
    links = [link(i + 1, signed) for i in range(n)]
    for k in range(steps):
        for i, (mav, b) in enumerate(links):
            hb = m2.MAVLink_heartbeat_message(2, 12, 0, 0, 4, 3)
            recs.append(rec(i, False, frame(mav, b, hb)))
            lat = int((47.397742 + 0.0001 * i) * 1e7)
            lon = int((8.545594 + 0.00005 * k * (1 if i % 2 else -1)) * 1e7)
            gp = m2.MAVLink_global_position_int_message(k * 1000, lat, lon, 588000, 100000,
                                                        500 * (1 if i % 2 else -1), 0, 0, 9000)
            recs.append(rec(i, i == n - 1, frame(mav, b, gp)))
    mav, b = links[0]
    adsb = m2.MAVLink_adsb_vehicle_message(0xABCDEF, 473980000, 85460000, 0, 590000, 9000,
                                           1000, 0, b"TEST1234", 14, 1, 0x1FF, 1200)
    recs.append(rec(5, True, frame(mav, b, adsb)))
    return bytes([1 if signed else 0]) + b"".join(recs) + extra

os.makedirs(out, exist_ok=True)
open(os.path.join(out, "fleet-unsigned"), "wb").write(fleet(False))
open(os.path.join(out, "fleet-signed"), "wb").write(fleet(True))
# Two frames in one datagram, and a MAVLink 1 heartbeat.
from pymavlink.dialects.v10 import common as m1
b1 = Buf(); v1 = m1.MAVLink(b1, srcSystem=9, srcComponent=1)
v1.send(m1.MAVLink_heartbeat_message(2, 12, 0, 0, 4, 3))
mav, b = link(4)
two = frame(mav, b, m2.MAVLink_heartbeat_message(2, 12, 0, 0, 4, 3)) + b1.data
open(os.path.join(out, "two-frames-v1"), "wb").write(bytes([0]) + rec(3, True, two))
