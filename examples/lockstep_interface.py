#!/usr/bin/env python3
"""A lock-step client of `rig serve` for an instrument whose law is a vector law over its
controller interface (protocol version 3, docs/lockstep.md#any-instruments-interface): the
electric gyro-compass's torquers or the vertical gyro's erection, each re-implementing the
instrument's built-in law from the observations the rig sends.

    rig serve --scenario gyrocompass-rolling-intercardinal-electric --listen 127.0.0.1:5555 &
    python3 examples/lockstep_interface.py 127.0.0.1:5555

It reads the rig's interface hello (the interface's signals and the resolved scenario as
JSON), answers every values frame with an actuations frame, and at the end prints the
summary's JSON line (with --quiet, only that) and exits with the rig's exit code.

With --roll AMPLITUDE_RAD,FREQUENCY_RAD_S,HEADING_RAD it also answers the rig's motion requests
(a scenario with motion.source = "inputs", as examples/cosim/ship-inputs-compass.toml): a ship
on a steady heading holding its position, rolling by AMPLITUDE_RAD*sin(FREQUENCY_RAD_S*t), as a
seakeeping model gives it (protocol version 2's motion frames, docs/lockstep.md#the-decks-motion).
"""

import json
import math
import socket
import struct
import sys

VERSION = 3
CLIENT_HELLO, END, MOTION_REQUEST, MOTION, INTERFACE_HELLO, VALUES, ACTUATIONS = 2, 5, 6, 7, 8, 9, 10
HEADER = struct.Struct("<IHH")  # length of the rest, version, kind
HELLO_FIXED = struct.Struct("<3dQQ")  # timestep, control period, duration, observations, actuations
# A motion request's payload (request index, t) and the motion answering it (the index, t, then
# pitch, roll, heading, heave, North and East, each followed by its rate).
MOTION_REQUEST_FMT = struct.Struct("<Qd")
MOTION_FMT = struct.Struct("<Qd12d")


def rolling(roll, t):
    """The motion inputs at t of a ship on a steady heading holding its position and rolling by
    amplitude*sin(frequency*t), `roll` = (amplitude (rad), frequency (rad/s), heading (rad))
    (docs/scenario.md#motion-from-outside)."""
    a, w, psi = roll
    return (0.0, 0.0, a * math.sin(w * t), a * w * math.cos(w * t), psi, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


class Electric:
    """The electric compass's built-in law (docs/gyrocompass.md#the-compensated-design): the
    apparent tilt through a first-order filter, −P·θ_f across the spin axis, −D·θ_f about the
    vertical (P, D and τ come with the observations)."""

    name = "electric (Python)"

    def __init__(self, scenario=None):
        self.filtered = None

    def actuate(self, o):
        a, dt, tau = o["apparent_tilt_rad"], o["dt_s"], o["filter_s"]
        theta = a if self.filtered is None or tau <= 0 else a + (self.filtered - a) * math.exp(-dt / tau)
        self.filtered = theta
        return (-o["pendulous_n_m"] * theta, -o["damping_n_m_rad"] * theta)


class Erection:
    """The vertical gyro's built-in laws (docs/vertical-gyro.md#the-erection-laws) from the
    scenario's [vertical] keys (a key left out of the resolved scenario is at its default)."""

    name = "erection (Python)"

    def __init__(self, scenario):
        v = scenario.get("vertical") or {}  # the resolved scenario as a dict
        self.law = v.get("erection", "constant-rate")
        self.rate = math.radians(v.get("erection_rate_deg_per_min", 2.5)) / 60
        self.tau = v.get("erection_time_constant_s", 120.0)
        self.band = math.radians(v.get("dead_band_deg", 0.1))
        self.fast_s = v.get("fast_erect_s", 0.0)
        self.fast_rate = math.radians(v.get("fast_erection_rate_deg_per_min", 20.0)) / 60
        self.fast_tau = v.get("fast_erection_time_constant_s", 15.0)
        turn = v.get("cutout_turn_rate_deg_s")
        self.turn = None if turn is None else math.radians(turn)
        self.force = v.get("cutout_specific_force_g")

    def actuate(self, o):
        x, y = o["tilt_x_rad"], o["tilt_y_rad"]
        if (self.turn is not None and abs(o["turn_rate_rad_s"]) > self.turn) or (
            self.force is not None and abs(o["specific_force_g"] - 1.0) > self.force
        ):
            return (0.0, 0.0)
        fast = o["t_s"] < self.fast_s
        if self.law == "proportional":
            tau = self.fast_tau if fast else self.tau
            return (-x / tau, -y / tau)
        n = math.hypot(x, y)
        if n > self.band and n > 0.0:
            k = (self.fast_rate if fast else self.rate) / n
            return (-x * k, -y * k)
        return (0.0, 0.0)


LAWS = {"electric gyro-compass torquers": Electric, "vertical-gyro erection rates": Erection}


def frames(sock):
    """The frames the rig sends: (kind, payload), until it closes."""
    buf = b""
    while True:
        while len(buf) >= 4 and len(buf) >= 4 + struct.unpack_from("<I", buf)[0]:
            n, version, kind = HEADER.unpack_from(buf)
            if version != VERSION:
                sys.exit(f"the rig speaks protocol version {version}, this client {VERSION}")
            yield kind, buf[8 : 4 + n]
            buf = buf[4 + n :]
        chunk = sock.recv(65536)
        if not chunk:
            return
        buf += chunk


def send(sock, kind, payload):
    sock.sendall(HEADER.pack(4 + len(payload), VERSION, kind) + payload)


def main():
    host, port = sys.argv[1].rsplit(":", 1)
    quiet = "--quiet" in sys.argv
    roll = None
    if "--roll" in sys.argv:
        roll = tuple(float(x) for x in sys.argv[sys.argv.index("--roll") + 1].split(","))
        if len(roll) != 3:
            sys.exit("--roll AMPLITUDE_RAD,FREQUENCY_RAD_S,HEADING_RAD: three numbers")
    sock = socket.create_connection((host, int(port)))
    sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
    rx = frames(sock)
    kind, payload = next(rx)
    if kind != INTERFACE_HELLO:
        sys.exit(f"expected the rig's interface hello (kind {INTERFACE_HELLO}), got kind {kind}")
    _, _, _, n_obs, n_act = HELLO_FIXED.unpack_from(payload)
    hello = json.loads(payload[HELLO_FIXED.size :])
    iface = hello["interface"]
    names = [s["name"] for s in iface["observations"]]
    law = LAWS[iface["name"]](hello["scenario"])
    send(sock, CLIENT_HELLO, b"lockstep_interface.py")
    values = struct.Struct(f"<QQ{n_obs}d")
    actuations = struct.Struct(f"<Q{n_act}d")
    for kind, payload in rx:
        if kind == VALUES:
            _, sample, *o = values.unpack(payload)
            send(sock, ACTUATIONS, actuations.pack(sample, *law.actuate(dict(zip(names, o)))))
        elif kind == MOTION_REQUEST:
            request, t = MOTION_REQUEST_FMT.unpack(payload)
            if roll is None:
                sys.exit("the rig asks for the deck's motion (its scenario has motion.source = \"inputs\"): give --roll")
            send(sock, MOTION, MOTION_FMT.pack(request, t, *rolling(roll, t)))
        elif kind == END:
            (status,) = struct.unpack_from("<I", payload)
            summary = payload[4:].decode()
            if not quiet:
                print(f"rig ended with exit code {status}", file=sys.stderr)
            print(summary)
            sys.exit(status)
        else:
            sys.exit(f"unexpected frame kind {kind}")
    sys.exit("the rig closed the connection before its end frame")


if __name__ == "__main__":
    main()
