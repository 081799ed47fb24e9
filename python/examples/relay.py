"""A correction law written in Python: relay ("bang-bang") erection with a dead band and a
cut-out above a deck rate, as many real directional gyros erect — the law of
examples/relay.rs, line for line, run through the same pipeline.

Outside the dead band the erection motor gives a fixed precession rate towards the apparent
horizontal, M = −H·rate·sign(s); inside it (|s| ≤ dead band) nothing; and while the deck turns
faster than the cut-out rate the erection is switched off.

    python python/examples/relay.py                    # the built-in relay-erection scenario
    python python/examples/relay.py --scenario FILE|NAME [--set KEY=VALUE ...] [--out DIR] [--force]

The flags are the Rust example's (`cargo run --release --example relay -- …`). It writes
DIR/relay-erection.{rrd,json} and the plots (DIR: out) and prints the summary's numbers; the
drift equals the Rust example's.
"""

import argparse
import math
import os
import sys

import gyro_rig as g


class RelayLaw:
    """Relay erection with a dead band and a rate cut-out."""

    name = "relay"

    def __init__(self, erection_rate_rad_s, dead_band_rad, cutout_rate_rad_s):
        #: Precession rate of H while the relay is on (rad/s).
        self.erection_rate_rad_s = erection_rate_rad_s
        #: Half-width of the dead band in the reading (rad).
        self.dead_band_rad = dead_band_rad
        #: Deck angular rate above which the erection is cut out (rad/s).
        self.cutout_rate_rad_s = cutout_rate_rad_s
        #: Whether the relay was cut out at the last sample, and the time spent cut out (s).
        self.cut_out = False
        self.cut_out_s = 0.0

    @classmethod
    def typical(cls):
        """A typical aviation DG's erection: 2°/min, dead band 0.1°, cut-out at 5°/s."""
        return cls(math.radians(2.0 / 60.0), math.radians(0.1), math.radians(5.0))

    def torques(self, i):
        wx, wy, wz = g.deck_angular_velocity(i.deck.q, i.deck.qd)
        deck_rate = math.sqrt(wx * wx + wy * wy + wz * wz)
        self.cut_out = deck_rate > self.cutout_rate_rad_s
        if self.cut_out:
            self.cut_out_s += i.dt_s
            return (0.0, 0.0)
        s = i.reading_rad
        outer = 0.0 if abs(s) <= self.dead_band_rad else -i.h_n_m_s * self.erection_rate_rad_s * math.copysign(1.0, s)
        return (outer, 0.0)


def main(argv):
    p = argparse.ArgumentParser(description="A scenario run with relay erection, a correction law in Python")
    p.add_argument("--scenario", default="relay-erection", help="a scenario file or a built-in name")
    p.add_argument("--mode", help="the paper's scenario for a correction mode instead")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a key (repeatable)")
    p.add_argument("--out", default="out", help="output folder (default: out)")
    p.add_argument("--force", action="store_true", help="replace a different run's results of the same name")
    a = p.parse_args(argv)
    if a.mode:
        scenario = g.Scenario.builtin(a.mode)
    elif os.path.isfile(a.scenario):
        scenario = g.Scenario.load(a.scenario)
    else:
        scenario = g.Scenario.builtin(a.scenario)
    if a.set:
        scenario.set(a.set)  # checked together, as the command line's --set
    out, force = a.out, a.force
    law = RelayLaw.typical()
    print(
        f"relay erection: {math.degrees(law.erection_rate_rad_s) * 60:.2f}°/min outside ±{math.degrees(law.dead_band_rad):.2f}°, "
        f"cut out above {math.degrees(law.cutout_rate_rad_s):.1f}°/s of deck rate"
    )
    run = g.run(scenario, record=True, out=out, law=law, force=force, progress=sys.stderr.isatty())
    s = run.summary
    print(f"scenario {s['scenario']} (law {s['mode']}), simulated {s['sim_time_s']} s in {s['steps']} steps")
    print(f"drift {s['drift_deg_per_h']} deg/h, tilt amplitude {s['tilt_amplitude_deg']}°, mean tilt {s['tilt_mean_deg']}°")
    print(f"cut out for {law.cut_out_s:.1f} s; summary {out}/{s['scenario']}.json, recording {run.recording}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
