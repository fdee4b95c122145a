"""Logging overhead per step: the same bus with the MCAP logger on and off, in one process.

The source publishes an engine-like set of signals (scalars, vectors, a quaternion, spanwise
arrays, lifting lines and a particle cloud); the bus runs ``--steps`` ticks, and the logger's
cost is the difference of wall time per step. Repetitions are interleaved (off, on, off, on ...)
and the median is reported, so slow drifts of a shared machine cancel.

Run: ``python benchmarks/mcap_logging.py [--steps 400] [--particles 5000] [--reps 3]``
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal
from vortexhub.plugins.mcap.logger import McapLogger


def engine_like_signals(n_span: int) -> list[Signal]:
    """About what the aero engine, a prescribed maneuver and monitors publish."""
    sigs = [Signal(f"aero/{c}") for c in ("CL", "CD", "CY", "Cm", "n_particles")]
    sigs += [Signal(f"aero/wing{i}/{c}") for i in range(3) for c in ("CL", "CD", "CT", "CQ")]
    sigs += [Signal("aero/force_B", "N", (3,), frame="B"),
             Signal("aero/moment_B", "N*m", (3,), frame="B"),
             Signal("vehicle/position_N", "m", (3,), frame="N"),
             Signal("vehicle/v_N", "m/s", (3,), frame="N"),
             Signal("vehicle/omega_B", "rad/s", (3,), frame="B"),
             Signal("vehicle/euler", "rad", (3,)),
             Signal("vehicle/q_NB", "1", (4,), start=[1.0, 0, 0, 0])]
    sigs += [Signal(f"aero/wing{i}/cl_span", "1", (n_span,)) for i in range(3)]
    sigs += [Signal("aero/lifting_lines_N", "m", (-1, 2, 3), frame="N", start=None),
             Signal("aero/particles", "mixed", (-1, 7), frame="N", start=None)]
    return sigs


class EngineLike(Plugin):
    """Publishes precomputed values (so the step itself costs almost nothing)."""

    def __init__(self, name: str, n_particles: int, n_span: int):
        super().__init__(name)
        self.sigs = engine_like_signals(n_span)
        rng = np.random.default_rng(0)
        self.values = {}
        for s in self.sigs:
            if s.name == "aero/particles":
                self.values[s.name] = rng.normal(size=(n_particles, 7))
            elif s.name == "aero/lifting_lines_N":
                self.values[s.name] = rng.normal(size=(3 * n_span, 2, 3))
            else:
                self.values[s.name] = rng.normal(size=s.shape)

    def spec(self) -> PluginSpec:
        return PluginSpec(outputs=self.sigs, feedthrough=False)

    def get_outputs(self):
        return self.values


def run_once(steps: int, n_particles: int, n_span: int, log: bool, folder: Path,
             particles_every: int) -> tuple[float, int]:
    plugins: list[Plugin] = [EngineLike("aero", n_particles, n_span)]
    if log:
        plugins.append(McapLogger("log", {"particles_every": particles_every}))
    bus = Bus(plugins, 1_000_000, steps, run_dir=folder)
    t0 = time.perf_counter()
    bus.run()
    wall = time.perf_counter() - t0
    size = (folder / "run.mcap").stat().st_size if log else 0
    return wall / (steps + 1), size


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=400)
    ap.add_argument("--particles", type=int, default=5000)
    ap.add_argument("--span", type=int, default=40, help="spanwise stations per surface")
    ap.add_argument("--particles-every", type=int, default=10)
    ap.add_argument("--reps", type=int, default=3)
    args = ap.parse_args()
    n_sig = len(engine_like_signals(args.span))
    print(f"{n_sig} signals, {args.particles} particles every {args.particles_every} ticks, "
          f"{3 * args.span} lifting-line segments, {args.steps} steps, {args.reps} reps")
    for n_particles in (0, args.particles):
        off, on, sizes = [], [], []
        for r in range(args.reps):
            with tempfile.TemporaryDirectory() as tmp:
                off.append(run_once(args.steps, n_particles, args.span, False, Path(tmp),
                                    args.particles_every)[0])
                dt, size = run_once(args.steps, n_particles, args.span, True,
                                    Path(tmp) / f"r{r}", args.particles_every)
                on.append(dt)
                sizes.append(size)
        m_off, m_on = statistics.median(off), statistics.median(on)
        print(f"particles {n_particles:>6}: off {m_off * 1e3:8.3f} ms/step, "
              f"on {m_on * 1e3:8.3f} ms/step, logging {(m_on - m_off) * 1e3:8.3f} ms/step, "
              f"file {sizes[0] / (args.steps + 1) / 1024:7.1f} KiB/step")


if __name__ == "__main__":
    main()
