"""The bus master: ordering, cycles, delays, multi-rate, failures (docs/design.md §2)."""

import numpy as np
import pytest

from vortexhub.core.bus import (
    Bus,
    BusBuildError,
    Connection,
    Observer,
    Plugin,
    PluginSpec,
    Role,
    Signal,
    Status,
    Terminate,
)
from vortexhub.core.bus.harness import drive


class Gain(Plugin):
    """y = k * u (feedthrough), or y = k * u_previous (non-feedthrough)."""

    def __init__(self, name, u, y, k=2.0, feedthrough=True, unit="1", shape=()):
        super().__init__(name)
        self.u, self.y, self.k, self.ft = u, y, k, feedthrough
        self.unit, self.shape = unit, shape
        self.held = np.zeros(shape)
        self.inp = np.zeros(shape)
        self.log = []

    def spec(self):
        return PluginSpec(inputs=[Signal(self.u, self.unit, self.shape)],
                          outputs=[Signal(self.y, self.unit, self.shape)],
                          feedthrough=self.ft)

    def set_inputs(self, inputs):
        self.inp = np.array(inputs[self.u])

    def get_outputs(self):
        return {self.y: self.k * (self.inp if self.ft else self.held)}

    def do_step(self, t_ns, dt_ns):
        self.log.append((t_ns, float(np.sum(self.inp))))
        self.held = self.inp


class Counter(Plugin):
    """Outputs its tick count; non-feedthrough source."""

    def __init__(self, name, y="src/n", period=1, fail_at=None, method="get_outputs"):
        super().__init__(name)
        self.y, self.period, self.n = y, period, 0
        self.fail_at, self.fail_method = fail_at, method
        self.finalized = None

    def spec(self):
        return PluginSpec(outputs=[Signal(self.y)], feedthrough=False, period=self.period)

    def get_outputs(self):
        if self.fail_method == "get_outputs" and self.n == self.fail_at:
            raise RuntimeError("boom")
        return {self.y: float(self.n)}

    def do_step(self, t_ns, dt_ns):
        self.n += 1
        if self.fail_method == "terminate" and self.n == self.fail_at:
            raise Terminate("reached the ground")

    def finalize(self, reason):
        self.finalized = reason


class Watch(Observer):
    def __init__(self, name, fail=False):
        super().__init__(name)
        self.fail, self.seen = fail, []

    def spec(self):
        return PluginSpec(role=Role.OBSERVER, observe_all=True)

    def observe(self, snap):
        if self.fail:
            raise ValueError("observer broke")
        self.seen.append((snap.tick, dict(snap.values)))


def run(plugins, steps=4, connections=None, **kw):
    bus = Bus(plugins, dt_ns=1_000_000, steps=steps, connections=connections,
              record_trace=True, **kw)
    return bus, bus.run()


def test_order_follows_feedthrough_edges_not_declaration():
    # declared consumer-first; the chain src -> a -> b must still run in dependency order
    b = Gain("b", "sig/a", "sig/b")
    a = Gain("a", "src/n", "sig/a")
    src = Counter("src")
    bus, report = run([b, a, src], steps=3)
    assert bus.wiring.order == ["src", "a", "b"]
    assert report.status == Status.OK
    # same-tick propagation: b = 2 * 2 * n at every tick
    assert bus.values["sig/b"] == pytest.approx(4 * 3.0)


def test_zero_delay_cycle_is_refused_with_the_cycle_printed():
    a = Gain("a", "sig/b", "sig/a")
    b = Gain("b", "sig/a", "sig/b")
    with pytest.raises(BusBuildError) as err:
        Bus([a, b], 1, 1).build()
    assert err.value.problems == ["zero-delay feedthrough cycle: "
                                  "a --sig/a--> b --sig/b--> a"]


def test_delay_edge_breaks_the_cycle_and_its_start_value_is_seen_at_tick_0():
    a = Gain("a", "sig/in", "sig/a", k=1.0)
    b = Gain("b", "sig/a", "sig/b", k=1.0)
    conn = [Connection("sig/b", "sig/in", delay=1, start=5.0)]
    bus, report = run([a, b], steps=3, connections=conn)
    assert report.status == Status.OK
    # tick 0: a sees the start value 5; every later tick sees b of the previous tick (= 5)
    assert a.log[0] == (0, 5.0)
    assert [v for _, v in a.log] == [5.0, 5.0, 5.0]


def test_non_feedthrough_plugin_sees_same_tick_values_before_its_step():
    # dynamics (non-feedthrough) runs first in the order but must integrate with the
    # load computed later in the same tick
    dyn = Gain("dyn", "sig/load", "sig/state", k=1.0, feedthrough=False)
    load = Gain("load", "sig/state", "sig/load", k=3.0)
    dyn.held = np.array(1.0)
    bus, report = run([dyn, load], steps=2)
    assert bus.wiring.order == ["dyn", "load"]
    assert report.status == Status.OK
    # state 1 -> load 3 seen by dyn's step at tick 0 (not the start value 0); then 3 -> 9
    assert dyn.log == [(0, 3.0), (1_000_000, 9.0)]
    inputs = [c for c in report.trace if c[0] == "dyn" and c[1] == "set_inputs"]
    assert inputs == [("dyn", "set_inputs", 0)] * 2 + [("dyn", "set_inputs", 1)] * 2 + [
        ("dyn", "set_inputs", 2)]


def test_multi_rate_plugin_holds_its_output_between_its_ticks():
    slow = Counter("slow", period=3)
    watch = Watch("watch")
    run([slow, watch], steps=7)
    seen = [float(v["src/n"]) for _, v in watch.seen]
    assert seen == [0, 0, 0, 1, 1, 1, 2, 2]


@pytest.mark.parametrize("unit,shape,fragment", [
    ("m", (), "unit mismatch: 'src/n' [1] of 'src' feeds 'src/n' [m] of 'g'"),
    ("1", (3,), "shape mismatch: 'src/n' () of 'src' feeds 'src/n' (3,) of 'g'"),
])
def test_unit_or_shape_mismatch_is_refused_at_build(unit, shape, fragment):
    g = Gain("g", "src/n", "sig/y", unit=unit, shape=shape)
    with pytest.raises(BusBuildError) as err:
        Bus([Counter("src"), g], 1, 1).build()
    assert fragment in err.value.problems


def test_unconnected_input_is_reported_with_a_hint():
    g = Gain("g", "src/m", "sig/y")
    with pytest.raises(BusBuildError) as err:
        Bus([Counter("src"), g], 1, 1).build()
    assert err.value.problems == ["input 'src/m' of 'g' is not connected: no plugin outputs "
                                  "it (did you mean 'src/n'?)"]


def test_failing_participant_ends_the_run_failed_and_every_finalize_runs():
    src = Counter("src", fail_at=2)
    g = Gain("g", "src/n", "sig/y")
    watch = Watch("watch")
    bus, report = run([src, g, watch], steps=10)
    assert report.status == Status.FAILED
    err = report.plugins["src"].error
    assert (err.plugin, err.method, err.tick) == ("src", "get_outputs", 2)
    assert "plugin 'src' failed in get_outputs at tick 2" in report.plugins["src"].message
    finals = [c[0] for c in report.trace if c[1] == "finalize"]
    # all of them, in reverse order, participants before observers (the log closes last)
    assert finals == ["g", "src", "watch"]
    assert src.finalized.startswith("failed")
    # the observer saw the failing tick with the failure in the health signal
    assert int(watch.seen[-1][1]["bus/health/src"]) == int(Status.FAILED)
    assert watch.seen[-1][0] == 2


def test_failing_observer_is_disabled_and_the_others_keep_observing():
    bad, good = Watch("bad", fail=True), Watch("good")
    _, report = run([Counter("src"), bad, good], steps=5)
    assert report.status == Status.WARNING
    assert report.plugins["bad"].status == Status.WARNING
    assert report.plugins["bad"].message.startswith("disabled after error")
    assert len(good.seen) == 6
    assert [c for c in report.trace if c[0] == "bad" and c[1] == "observe"] == [
        ("bad", "observe", 0)]


def test_terminate_ends_the_run_cleanly_after_observing_the_last_state():
    src = Counter("src", fail_at=3, method="terminate")
    watch = Watch("watch")
    _, report = run([src, watch], steps=10)
    assert report.status == Status.TERMINATE
    assert report.plugins["src"].message == "reached the ground"
    assert [float(v["src/n"]) for _, v in watch.seen] == [0, 1, 2, 3]
    assert report.steps == 3


def test_harness_records_outputs_and_the_execution_graph():
    g = Gain("g", "u/x", "y/x", k=3.0)
    res = drive(g, {"u/x": 2.0}, steps=2, dt=0.5)
    assert res.outputs["y/x"].tolist() == [6.0, 6.0, 6.0]
    assert res.trace == [
        ("g", "setup", -1), ("g", "initialize", -1),
        ("g", "set_inputs", 0), ("g", "get_outputs", 0), ("g", "do_step", 0),
        ("g", "set_inputs", 1), ("g", "get_outputs", 1), ("g", "do_step", 1),
        ("g", "set_inputs", 2), ("g", "get_outputs", 2), ("g", "finalize", 3),
    ]


class Grower(Plugin):
    """A variable-length output whose length is the tick number."""

    def spec(self):
        return PluginSpec(outputs=[Signal("cloud/x", "m", (-1, 3), start=None)],
                          feedthrough=False)

    def initialize(self, t_ns):
        self.n = 0

    def get_outputs(self):
        return {"cloud/x": np.zeros((self.n, 3))}

    def do_step(self, t_ns, dt_ns):
        self.n += 1


def test_harness_keeps_variable_length_outputs_per_tick():
    res = drive(Grower("g"), steps=2)
    assert [a.shape for a in res.outputs["cloud/x"]] == [(0, 3), (1, 3), (2, 3)]


def test_units_are_compared_algebraically():
    """``N*m`` feeds ``m*N`` (same unit, reference: core/units.py); ``N`` does not feed ``kN``."""
    class Src(Counter):
        def __init__(self, name, unit):
            super().__init__(name, "src/m")
            self.unit = unit

        def spec(self):
            return PluginSpec(outputs=[Signal("src/m", self.unit)], feedthrough=False)

    Bus([Src("src", "N*m"), Gain("g", "src/m", "g/y", unit="m*N")], 1, 2).build()
    with pytest.raises(BusBuildError, match=r"unit mismatch: 'src/m' \[N\] of 'src' feeds "
                                            r"'src/m' \[kN\] of 'g'"):
        Bus([Src("src", "N"), Gain("g", "src/m", "g/y", unit="kN")], 1, 2).build()


def test_a_float_signal_on_a_boolean_input_is_a_wiring_problem():
    class Flag(Gain):
        def spec(self):
            return PluginSpec(inputs=[Signal("src/n", dtype="bool")], outputs=[])

    with pytest.raises(BusBuildError, match=r"type mismatch: 'src/n' \(float64\) of 'src' "
                                            "feeds the boolean input 'src/n' of 'f'"):
        Bus([Counter("src"), Flag("f", "src/n", "f/y")], 1, 2).build()


def test_the_root_cause_stays_first_when_finalize_also_fails():
    class Both(Counter):
        def finalize(self, reason):
            raise RuntimeError("cleanup failed too")

    report = Bus([Both("src", fail_at=1)], 1, 4).run()
    msg = report.plugins["src"].message
    assert report.status == Status.FAILED
    assert msg.index("boom") < msg.index("cleanup failed too")
