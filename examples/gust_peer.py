"""Example remote peer: a vertical "1 - cos" gust met by a wing, served over Zenoh.

Run it as its own process (the scenario ``remote_gust`` connects to it)::

    python examples/gust_peer.py --listen tcp/127.0.0.1:7450
    vortexhub run remote_gust

The engine has one uniform freestream (``engine.freestream_N``), so the gust enters as what the
wing sees of it: its velocity through the air. A gust of upward air speed ``w_g(t)`` (NED:
air velocity ``u_g = (0, 0, -w_g)``) met at constant flight velocity ``v0_N`` is the wing
moving at ``v_N = v0_N - u_g = v0_N + (0, 0, w_g)`` through still air, at the position
``p(t) = v0_N t + (0, 0, ∫ w_g dt)`` (integrated exactly). The model publishes both
(``vehicle/v_N`` [m/s], ``vehicle/position_N`` [m], frame N) and ``gust/w`` [m/s]; it reads
the engine's ``aero/CL`` for its figure ``gust/CL_peak``. Its outputs depend on time only
(no feedthrough), so the remote plugin needs one round trip a tick.

    w_g(t) = w_max / 2 (1 - cos(2 pi (t - t0) / T))   for t0 <= t <= t0 + T, else 0

The same class runs in-process with ``use: gust_peer:GustModel`` once this module is imported
(``tests/integration/test_remote_gust.py`` compares the two).
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from pydantic import Field

from vortexhub.core.bus import Plugin, PluginSpec, Signal
from vortexhub.core.config.base import StrictModel
from vortexhub.core.signals import shared


class GustConfig(StrictModel):
    """Gust and flight: ``v0_N`` [m/s] (N), ``w_max`` [m/s] upward peak, ``t0``, ``T`` [s]."""

    v0_N: list[float] = Field(default_factory=lambda: [49.7, 0.0, 0.0], min_length=3,
                              max_length=3)
    w_max: float = 2.0
    t0: float = 0.01
    T: float = 0.05


class GustModel(Plugin):
    """Vertical 1-cos gust: the wing's velocity and position through the air (N frame)."""

    Config = GustConfig

    def spec(self) -> PluginSpec:
        outputs = [shared("vehicle/v_N", start=list(self.config.v0_N)),
                   shared("vehicle/position_N"),
                   Signal("gust/w", "m/s", doc="upward gust speed at the wing")]
        inputs = [shared("aero/CL", optional=True, doc="lift coefficient (figure CL_peak)")]
        return PluginSpec(inputs=inputs, outputs=outputs, feedthrough=False,
                          doc=self.doc_line())

    def initialize(self, t_ns: int) -> None:
        self._t = t_ns / 1e9
        self._cl_peak = -math.inf

    def _w(self, t: float) -> tuple[float, float]:
        """Gust speed [m/s] and its integral since 0 [m] at time ``t`` [s]."""
        c = self.config
        tau = min(max(t - c.t0, 0.0), c.T)
        w = 0.5 * c.w_max * (1.0 - math.cos(2.0 * math.pi * tau / c.T)) if tau < c.T else 0.0
        z = 0.5 * c.w_max * (tau - c.T / (2.0 * math.pi) * math.sin(2.0 * math.pi * tau / c.T))
        return w, z

    def set_inputs(self, inputs) -> None:
        self._cl_peak = max(self._cl_peak, float(inputs["aero/CL"]))

    def get_outputs(self):
        v0 = np.asarray(self.config.v0_N, dtype=float)
        w, z = self._w(self._t)
        return {"vehicle/v_N": v0 + np.array([0.0, 0.0, w]),
                "vehicle/position_N": v0 * self._t + np.array([0.0, 0.0, z]),
                "gust/w": w}

    def do_step(self, t_ns: int, dt_ns: int):
        self._t = (t_ns + dt_ns) / 1e9

    def summary(self) -> dict[str, float]:
        return {"gust/CL_peak": self._cl_peak}

    def checkpoint(self):
        return {"t": self._t, "cl_peak": self._cl_peak}

    def restore(self, state) -> None:
        self._t, self._cl_peak = state["t"], state["cl_peak"]


def main(argv=None) -> None:
    """Serve the gust model until interrupted (prints ``ready`` once serving)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--key", default="vortexhub/peers/gust")
    ap.add_argument("--listen", action="append", help="endpoint (tcp/127.0.0.1:7450)")
    ap.add_argument("--w-max", type=float, default=GustConfig().w_max, help="[m/s]")
    args = ap.parse_args(argv)
    from vortexhub.remote import serve

    model = GustModel("gust", {"w_max": args.w_max})
    serve(model, key=args.key, listen=args.listen or ["tcp/127.0.0.1:7450"],
          ready=lambda: print("ready", flush=True))


if __name__ == "__main__":
    main()
