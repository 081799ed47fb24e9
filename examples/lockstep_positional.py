#!/usr/bin/env python3
"""Positional correction from outside the rig, over `rig serve`'s lock-step socket.

    rig serve --mode positional --listen 127.0.0.1:5555 &
    python3 examples/lockstep_positional.py 127.0.0.1:5555

Each control period the rig sends an observation (docs/lockstep.md); this client answers with
the paper's positional law M = -eps*H*s on the outer axis, eps from the rig's hello (the
scenario's correction.epsilon_per_s), and nothing on the inner axis. When the run ends the rig
sends its summary; the client prints the drift (deg/h) as its last line and exits with the
rig's exit code. Only the standard library: copy this file anywhere.

Options: --name NAME (the name the rig's provenance records), --stop-after N (close the
connection after N answers: a client that goes away mid-run), --realtime (for
`rig serve --realtime`: SCHED_FIFO, memory locked, no garbage collection in the loop; what was
refused is said on stderr and the client goes on without it), --rolling [AMPLITUDE_RAD] (answer
the rig's motion requests, for a scenario whose deck moves as the client says, with the paper's
rolling: protocol version 2's motion frames), --quiet.
"""

import ctypes
import ctypes.util
import gc
import json
import math
import os
import socket
import struct
import sys
import time

VERSION = 3
HELLO, CLIENT_HELLO, OBSERVATION, TORQUES, END, MOTION_REQUEST, MOTION = 1, 2, 3, 4, 5, 6, 7
HEADER = struct.Struct("<IHH")  # length of the rest, version, kind
HELLO_FIXED = struct.Struct("<7d")  # timestep, control period, duration, H, eps, ki/H, max torque
# An observation's payload: step, sample, t, dt, reading, raw, H, alpha, beta, outer, inner,
# pendulum, spin rate, vehicle position[3], velocity[3], deck q[6], qd[6], qdd[6]
# (struct.Struct("<QQ" + "d" * 35) unpacks it whole; the loop below reads two fields).
TORQUES_FMT = struct.Struct("<IHHQdd")
# Version 2: a motion request's payload (request index, t) and the motion answering it (the index,
# t, then pitch, roll, heading, heave, North and East, each followed by its rate).
MOTION_REQUEST_FMT = struct.Struct("<Qd")
MOTION_FMT = struct.Struct("<IHHQd12d")


def rolling(amplitude_rad, t):
    """The paper's rolling as a seakeeping model gives it: pitch = roll = amplitude*sin(t)
    (sigma = 1 rad/s, Delta = 0), their rates, and a ship on a steady heading holding its
    position: the motion inputs at t (docs/scenario.md#motion-from-outside)."""
    p, r = amplitude_rad * math.sin(t), amplitude_rad * 1.0 * math.cos(t)
    return (p, r, p, r, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


def realtime():
    """SCHED_FIFO 10 (as rig serve --realtime's own thread) and all memory locked, so that no other
    process and no page evicted by the kernel delays an answer; each where permitted (root, or
    CAP_SYS_NICE and CAP_IPC_LOCK), else said on stderr. Returns what was granted."""
    granted = []
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(10))
        granted.append("SCHED_FIFO 10")
    except (PermissionError, AttributeError, OSError) as e:
        print(f"lockstep: SCHED_FIFO refused ({e}): normal scheduling", file=sys.stderr)
    libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6", use_errno=True)
    MCL_CURRENT, MCL_FUTURE = 1, 2
    if os.geteuid() == 0 and libc.mlockall(MCL_CURRENT | MCL_FUTURE) == 0:
        granted.append("memory locked")
    else:
        print("lockstep: memory not locked (mlockall needs root)", file=sys.stderr)
    return granted


class Connection:
    def __init__(self, address):
        host, port = address.rsplit(":", 1)
        # The rig may still be starting: try for up to 10 s.
        for attempt in range(100):
            try:
                self.sock = socket.create_connection((host, int(port)))
                break
            except ConnectionRefusedError:
                if attempt == 99:
                    raise
                time.sleep(0.1)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = bytearray()

    def frame(self):
        """The next (kind, payload), or None when the rig closed the connection."""
        while True:
            if len(self.buf) >= 4:
                (length,) = struct.unpack_from("<I", self.buf)
                if len(self.buf) >= 4 + length:
                    _, version, kind = HEADER.unpack_from(self.buf)
                    payload = bytes(self.buf[8 : 4 + length])
                    del self.buf[: 4 + length]
                    if version != VERSION:
                        raise SystemExit(f"lockstep: the rig speaks protocol {version}, this client {VERSION}")
                    return kind, payload
            chunk = self.sock.recv(65536)
            if not chunk:
                return None
            self.buf += chunk

    def send(self, kind, payload):
        self.sock.sendall(HEADER.pack(4 + len(payload), VERSION, kind) + payload)


def main(argv):
    import argparse

    p = argparse.ArgumentParser(description="positional correction over rig serve's lock-step socket")
    p.add_argument("address", metavar="HOST:PORT")
    p.add_argument("--name", default="examples/lockstep_positional.py", help="the name the rig's provenance records")
    p.add_argument("--stop-after", type=int, default=None, metavar="N", help="close the connection after N answers")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--realtime", action="store_true", help="for rig serve --realtime: SCHED_FIFO and locked memory where permitted")
    p.add_argument("--rolling", type=float, nargs="?", const=math.radians(2.864789), default=None, metavar="AMPLITUDE_RAD",
                   help="answer the rig's motion requests (a scenario with motion.source = \"inputs\") with the paper's rolling, pitch = roll = AMPLITUDE_RAD*sin(t) (default 2.864789 deg)")
    a = p.parse_args(argv)
    name, stop_after, quiet, address = a.name, a.stop_after, a.quiet, a.address
    if a.realtime:
        granted = realtime()
        if not quiet:
            print(f"lockstep: real-time: {', '.join(granted) or 'nothing granted'}", file=sys.stderr)

    c = Connection(address)
    kind, payload = c.frame()
    if kind != HELLO:
        raise SystemExit(f"lockstep: expected the rig's hello, got kind {kind}")
    timestep, period, duration, h, eps, kih, max_torque = HELLO_FIXED.unpack_from(payload)
    scenario = json.loads(payload[HELLO_FIXED.size :])
    if not quiet:
        print(f"lockstep: {scenario['name']}: control period {period} s, {duration} s, eps = {eps} 1/s", file=sys.stderr)
    c.send(CLIENT_HELLO, name.encode())

    k = eps * h  # as the rig's own LinearLaw: k = eps*H, M = -(k*s)
    answers = 0
    # The hot loop reads frames straight from the buffer: sample index and reading at their
    # offsets (frame offset 16: sample; 24, 32: t, dt; 40: reading), one send per answer.
    sample_reading = struct.Struct("<Q16xd").unpack_from
    header = HEADER.unpack_from
    pack = TORQUES_FMT.pack
    sock, recv, buf = c.sock, c.sock.recv, c.buf
    if a.realtime:
        # The loop makes no reference cycles: a collection would only cost time in it.
        gc.disable()
    while True:
        while len(buf) < 8 or len(buf) < 4 + header(buf)[0]:
            chunk = recv(65536)
            if not chunk:
                raise SystemExit("lockstep: the rig closed the connection without an end frame")
            buf += chunk
        length, version, kind = header(buf)
        if version != VERSION:
            raise SystemExit(f"lockstep: the rig speaks protocol {version}, this client {VERSION}")
        if kind == OBSERVATION:
            sample, reading = sample_reading(buf, 16)
            del buf[: 4 + length]
            if stop_after is not None and answers >= stop_after:
                sock.close()
                return 0
            sock.sendall(pack(4 + 24, VERSION, TORQUES, sample, -(k * reading), 0.0))
            answers += 1
        elif kind == MOTION_REQUEST:
            request, t = MOTION_REQUEST_FMT.unpack_from(buf, 8)
            del buf[: 4 + length]
            if a.rolling is None:
                raise SystemExit("lockstep: the rig asks for the deck's motion (its scenario has motion.source = \"inputs\"): give --rolling")
            sock.sendall(MOTION_FMT.pack(4 + 16 + 96, VERSION, MOTION, request, t, *rolling(a.rolling, t)))
        elif kind == END:
            (status,) = struct.unpack_from("<I", buf, 8)
            summary = json.loads(bytes(buf[12 : 4 + length]))
            drift = summary.get("drift_deg_per_h")
            if not quiet:
                print(f"lockstep: run ended with exit code {status} after {answers} answers", file=sys.stderr)
                if a.realtime:
                    import resource

                    u = resource.getrusage(resource.RUSAGE_SELF)
                    print(f"lockstep: page faults {u.ru_minflt} minor, {u.ru_majflt} major; context switches {u.ru_nvcsw} voluntary, {u.ru_nivcsw} involuntary", file=sys.stderr)
            print(repr(drift) if drift is not None else "nan")
            return status
        else:
            raise SystemExit(f"lockstep: unexpected frame kind {kind}")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
