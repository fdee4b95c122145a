"""The ``fmu`` plugin: an FMI 2.0 or 3.0 co-simulation FMU as a bus participant.

Per tick (the bus's master algorithm; FMI co-simulation's set-inputs / do-step / get-outputs)::

    setup:       build a shipped FMU if needed; unzip it into <run>/.tmp/<plugin>/ (the run
                 folder's scratch, removed at finalize and at the run's end); instantiate;
                 check step == period * dt
    initialize:  setupExperiment(t0, tolerance) -> start values (initial approx)
                 -> enterInitializationMode -> the other start values -> exitInitializationMode
    set_inputs:  fmu_input = scale * bus[index] + offset        (set on the FMU at once)
    get_outputs: bus[index] = scale * fmu_output + offset       (no time advance)
    do_step:     doStep(t_k, period * dt); a termination request -> Status.TERMINATE with the
                 FMU's message; an FMI error -> FMIError (the bus makes it PluginError with
                 the plugin, the method and the tick)
    finalize:    terminate (not after an FMI error: FMI allows only free then) and free, always

The spec follows the model description: inputs and outputs are the mapped variables (an FMI 3
array with its own shape); an output is feedthrough when ``<ModelStructure>`` lists a mapped
input among its dependencies, or lists no dependencies at all (conservative), unless its map
says ``feedthrough:``. ``checkpoint()`` returns the serialized FMU state when the FMU can
serialize it (else a state handle kept until finalize, valid in this process only; no
``canGetAndSetFMUstate``: NotImplementedError) with the held outputs and the samples of the
figures, and ``restore()`` sets it back, also in a fresh run of the same scenario.
"""

from __future__ import annotations

import functools
import logging
import shutil
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from vortexhub.adapters.fmi import FMU, FMIError
from vortexhub.adapters.fmi_model import INTEGER_TYPES, REAL_TYPES
from vortexhub.core.bus import Plugin, PluginSpec, SetupContext, Signal, Status
from vortexhub.core.bus.plugin import scratch_dir
from vortexhub.core.signals import frame_of
from vortexhub.plugins.fmu import checks, units
from vortexhub.plugins.fmu.build import resolve_fmu
from vortexhub.plugins.fmu.config import FMUConfig, SignalMap, check_config
from vortexhub.plugins.fmu.metrics import step_response

_DTYPES = {"real": "float64", "integer": "int64", "boolean": "bool"}


def _kind(fmi_type: str) -> str:
    if fmi_type in REAL_TYPES:
        return "real"
    if fmi_type in INTEGER_TYPES:
        return "integer"
    if fmi_type == "Boolean":
        return "boolean"
    raise TypeError(f"FMU variables of type {fmi_type} cannot be mapped to the bus")


def _keeps_failure(method):
    """Remember an FMI error of ``method`` so that ``finalize`` does not call terminate."""

    @functools.wraps(method)
    def wrapper(self, *args, **kwargs):
        try:
            return method(self, *args, **kwargs)
        except FMIError as exc:
            self._failed = self._failed or exc
            raise

    return wrapper


@dataclass(frozen=True)
class _Link:
    var: str
    entry: SignalMap


class FMUPlugin(Plugin):
    """Any FMI 2/3 co-simulation FMU: controllers, structural models, sensors (fmpy)."""

    Config = FMUConfig

    @classmethod
    def check_config(cls, config: FMUConfig) -> list[str]:
        """Problems of ``config`` against the FMU's model description (also run by Config)."""
        return check_config(config)

    def __init__(self, name: str, config=None):
        if config is None:  # `vortexhub plugins` builds a default instance to list signals
            raise ValueError("its signals are the FMU variables that config maps; "
                             "`vortexhub fmu-info PATH` lists an FMU's variables")
        super().__init__(name, config)
        self.fmu: FMU | None = None
        self._handles: list = []
        self._failed: FMIError | None = None
        self._initialized = False
        self._track: list[tuple[float, float, float]] = []
        self._reported: list[tuple[float, list[float]]] = []
        self._now: dict[str, float] = {}

    # ------------------------------------------------------------------ spec
    def _groups(self, links: Mapping[str, SignalMap]) -> dict[str, list[_Link]]:
        groups: dict[str, list[_Link]] = {}
        for var, entry in links.items():
            if entry.function is None:
                groups.setdefault(entry.signal, []).append(_Link(var, entry))
        return groups

    def _published(self) -> list[_Link]:
        """Inputs that follow a time function and publish it under ``signal``."""
        return [_Link(v, e) for v, e in self.config.inputs.items()
                if e.function is not None and e.signal]

    def _bus_unit(self, links: list[_Link]) -> str:
        entry = links[0].entry
        if entry.unit:
            return entry.unit
        fmu_unit = self.config.model_info().variables[links[0].var].unit
        return units.bus_style(fmu_unit) if fmu_unit else "1"

    def _shape(self, links: list[_Link]) -> tuple[int, ...]:
        """Bus shape: an FMI 3 array variable's own shape, else the map's."""
        var = self.config.model_info().variables[links[0].var]
        return var.shape if var.shape and links[0].entry.index is None else \
            links[0].entry.bus_shape()

    def spec(self) -> PluginSpec:
        """Inputs, outputs and feedthrough from the config and the model description."""
        info = self.config.model_info()
        mapped_inputs = {v for v, e in self.config.inputs.items() if e.function is None}
        inputs = []
        for signal, links in self._groups(self.config.inputs).items():
            kinds = {_kind(info.variables[lk.var].type) for lk in links}
            if any(lk.entry.threshold is not None for lk in links):
                kinds = {"real"}  # a thresholded Boolean input reads a number
            inputs.append(Signal(signal, self._bus_unit(links), self._shape(links),
                                 _DTYPES[kinds.pop()] if len(kinds) == 1 else "float64",
                                 frame=frame_of(signal),
                                 optional=all(lk.entry.optional for lk in links),
                                 doc=f"FMU input {', '.join(lk.var for lk in links)}"))
        outputs, feedthrough = [], {}
        for signal, links in self._groups(self.config.outputs).items():
            kind = _kind(info.variables[links[0].var].type)
            shape = self._shape(links)
            start = np.zeros(shape, dtype=_DTYPES[kind])
            for lk in links:
                value = lk.entry.start if lk.entry.start is not None else 0
                if lk.entry.index is None:
                    start[...] = value
                else:
                    start[lk.entry.index] = value
            outputs.append(Signal(signal, self._bus_unit(links), shape, _DTYPES[kind],
                                  frame=frame_of(signal), start=start, doc=f"FMU output "
                                  f"{', '.join(lk.var for lk in links)}"))
            feedthrough[signal] = any(
                lk.entry.feedthrough if lk.entry.feedthrough is not None
                else info.depends_on_inputs(lk.var, mapped_inputs) for lk in links)
        for lk in self._published():
            outputs.append(Signal(lk.entry.signal, self._bus_unit([lk]), (),
                                  start=float(lk.entry.function.value(0.0)),
                                  doc=f"time function of FMU input {lk.var}"))
            feedthrough[lk.entry.signal] = False
        return PluginSpec(inputs=inputs, outputs=outputs, feedthrough=feedthrough,
                          doc=f"FMU {self.config.fmu} ({info.model_name}, FMI "
                              f"{info.fmi_version})")

    # ------------------------------------------------------------------ lifecycle
    def setup(self, ctx: SetupContext) -> None:
        """Build (shipped FMU) and instantiate; check the FMU step against period * dt."""
        cfg = self.config
        self.step_ns = ctx.period * ctx.dt_ns
        if cfg.step is not None:
            why = checks.step_mismatch(cfg.step, ctx.period, ctx.dt_ns)
            if why:
                raise ValueError(why)
        default = cfg.model_info().default_step
        if cfg.step is None and default is not None and round(default * 1e9) != self.step_ns:
            # coarser than the FMU's author chose: a warning; finer: only noted
            level = logging.WARNING if self.step_ns > round(default * 1e9) else logging.INFO
            ctx.log.log(level, "FMU %s: its default step (DefaultExperiment stepSize) is %g s but "
                        "it steps every %g s here (period %d x dt %g s); give `step:` to "
                        "confirm the step, or set the period", cfg.fmu, default,
                        self.step_ns / 1e9, ctx.period, ctx.dt_ns / 1e9)
        path = resolve_fmu(cfg.fmu, cfg.shipped_version) if cfg.path is None else cfg.path
        self._scratch = scratch_dir(ctx.run_dir, self.name)
        if self._scratch is not None and Path(path).is_file():  # unzipped in the run folder
            import zipfile

            with zipfile.ZipFile(path) as zf:  # member names kept inside the folder
                zf.extractall(self._scratch / "fmu")
            path = self._scratch / "fmu"
        self.fmu = FMU(path, cfg.instance_name or self.name, logger=ctx.log.getChild("fmu"),
                       logging_on=cfg.logging_on)
        info = self.fmu.info
        self._in = self._tables(cfg.inputs, info, cfg, "inputs")
        self._out = self._tables(cfg.outputs, info, cfg, "outputs")
        self._held = {s.name: s.start_value() for s in self.spec().outputs}

    @staticmethod
    def _tables(links: Mapping[str, SignalMap], info, cfg, key) -> dict[tuple[str, str], tuple]:
        """Per (kind, FMI type): (names, (entry, size, scale, offset) rows), one FMI call each.

        ``size`` is 0 for a scalar; scale and offset are the entry's or from ``convert:``.
        """
        tables: dict[tuple[str, str], tuple[list, list]] = {}
        for var, entry in links.items():
            v = info.variables[var]
            names, rows = tables.setdefault((_kind(v.type), v.type), ([], []))
            names.append(var)
            rows.append((entry, v.size if v.shape else 0, *cfg.scale_offset(key, var)))
        return {k: (tuple(n), r) for k, (n, r) in tables.items()}

    @_keeps_failure
    def initialize(self, t_ns: int) -> None:
        """Set up the experiment, set the start values, initialise.

        As fmpy's ``simulate_fmu``: variables with ``initial = approx`` (not inputs) before
        initialisation mode, every other one in it.
        """
        fmu, cfg = self.fmu, self.config
        early: dict[tuple, tuple[list, list]] = {}
        late: dict[tuple, tuple[list, list]] = {}
        for name, value in cfg.all_start_values().items():
            var = fmu.info.variables[name]
            table = early if var.initial == "approx" and var.causality != "input" else late
            names, values = table.setdefault((_kind(var.type), var.type), ([], []))
            names.append(name)
            values.extend(value if isinstance(value, list) else [value])
        fmu.setup_experiment(start_time=t_ns / 1e9, tolerance=cfg.tolerance)
        for (kind, _), (names, values) in early.items():
            getattr(fmu, f"set_{kind}")(names, values)
        fmu.enter_initialization_mode()
        for (kind, _), (names, values) in late.items():
            getattr(fmu, f"set_{kind}")(names, values)
        fmu.exit_initialization_mode()
        self._initialized = True

    def _boolean(self, e: SignalMap, v: np.ndarray) -> np.ndarray:
        if e.threshold is not None:
            return v > e.threshold
        if v.dtype != np.bool_:
            raise TypeError(f"plugin '{self.name}': bus signal '{e.signal}' ({v.dtype}) feeds a "
                            "Boolean FMU input: publish a bool signal or give `threshold:` "
                            "(true where the value is above it)")
        return v

    @_keeps_failure
    def set_inputs(self, inputs: Mapping[str, np.ndarray]) -> None:
        """Convert the bus values and set them on the FMU."""
        for (kind, _), (names, rows) in self._in.items():
            values = []
            for name, (e, size, scale, offset) in zip(names, rows, strict=True):
                if e.function is not None:
                    f = float(e.function.value(self.fmu.time))
                    if kind == "boolean":  # true above the threshold, else where non-zero
                        values.append(f > e.threshold if e.threshold is not None else f != 0.0)
                    else:
                        values.append(scale * f + offset)
                    self._now[name] = values[-1]
                    continue
                v = np.asarray(inputs[e.signal])
                v = v[e.index] if e.index is not None else v
                if kind == "real":
                    v = scale * v.astype(float) + offset
                elif kind == "boolean":
                    v = self._boolean(e, v)
                if size:
                    values.extend(v.ravel().tolist())
                else:
                    values.append(v.item())
                    self._now[name] = values[-1]
            getattr(self.fmu, f"set_{kind}")(names, values)

    @_keeps_failure
    def get_outputs(self) -> dict[str, np.ndarray]:
        """Read the FMU outputs and convert them to bus values."""
        out = {k: v.copy() for k, v in self._held.items()}
        if self.config.report:
            self._record()
        for (kind, _), (names, rows) in self._out.items():
            flat = getattr(self.fmu, f"get_{kind}")(names)
            pos = 0
            for e, size, scale, offset in rows:
                v = np.asarray(flat[pos:pos + size]) if size else flat[pos]
                pos += size or 1
                v = scale * v + offset if kind == "real" else v
                if e.index is None:
                    out[e.signal][...] = np.reshape(v, out[e.signal].shape)
                else:
                    out[e.signal][e.index] = v
        for lk in self._published():
            out[lk.entry.signal][...] = float(lk.entry.function.value(self.fmu.time))
        self._held = out
        return out

    @_keeps_failure
    def do_step(self, t_ns: int, dt_ns: int) -> Status | None:
        """One FMU step; TERMINATE with the FMU's message when it asks to stop."""
        track = self.config.step_response
        if track is not None:  # the inputs this step acts on (the final ones of tick k)
            self._track.append((t_ns / 1e9, self._now[track.setpoint],
                                self._now[track.measurement]))
        result = self.fmu.do_step(t_ns / 1e9, dt_ns / 1e9)
        if result.terminate:
            self.message = (f"FMU '{self.fmu.name}' asked to terminate at t = "
                            f"{result.time:.9g} s: {result.message}")
            return Status.TERMINATE
        return None

    def _record(self) -> None:
        """Sample the ``report:`` variables (FMU units) at the FMU's current time."""
        names = tuple(self.config.report)
        t = self.fmu.time
        values = [float(self.fmu.get([n])[0]) for n in names]
        if self._reported and self._reported[-1][0] == t:
            self._reported[-1] = (t, values)
        else:
            self._reported.append((t, values))

    def _report_figures(self) -> dict[str, float]:
        if len(self._reported) < 3:
            return {}
        t = np.array([row[0] for row in self._reported])
        figures = {}
        for j, name in enumerate(self.config.report):
            y = np.array([row[1][j] for row in self._reported])
            key = f"{self.name}_{name}"
            figures.update({f"{key}_final": float(y[-1]), f"{key}_max": float(y.max()),
                            f"{key}_min": float(y.min())})
            if y[-1] != y[0]:
                resp = step_response(t, np.full_like(y, y[-1]), y, t_step=float(t[0]))
                figures.update({f"{key}_overshoot_pct": resp["overshoot_pct"],
                                f"{key}_settling_time_s": resp["settling_time_s"]})
        return figures

    def summary(self) -> dict[str, float]:
        """Figures for ``summary.json``, keyed ``<plugin>_...``.

        ``report:`` variables: final value, extremes, overshoot and settling time relative to
        the final value, sampled at every output time. ``step_response:``: the figures of
        :func:`vortexhub.plugins.fmu.metrics.step_response` from the inputs each FMU step
        acted on (t_0 .. t_K-1).
        """
        figures = self._report_figures()
        track = self.config.step_response
        if track is None or len(self._track) < 3:
            return figures
        t, r, y = (np.array(c, dtype=float) for c in zip(*self._track, strict=True))
        figures.update({f"{self.name}_{k}": v for k, v in
                        step_response(t, r, y, track.t_step).items()})
        return figures

    def finalize(self, reason: str) -> None:
        """Terminate and free the FMU (always; after an FMI error only free).

        FMI 2 and 3 allow only free (or reset) after a function returned an error, so a failed
        FMU is not terminated: the root cause stays the plugin's error, not a later one of
        ``fmiXTerminate``.
        """
        if self.fmu is None:
            self._remove_scratch()
            return
        try:
            if self._failed is not None:
                self.fmu.log.info("not calling terminate after %s (FMI: free only)",
                                  self._failed.function)
                self._handles = []
            for handle in self._handles:
                self.fmu.free_state(handle)
            self._handles = []
            if self._initialized and self._failed is None:
                self.fmu.terminate()
        finally:
            try:
                self.fmu.free()
            finally:
                self.fmu = None
                self._remove_scratch()

    def _remove_scratch(self) -> None:
        """The FMU unzipped into the run folder's scratch folder, removed (idempotent)."""
        scratch, self._scratch = getattr(self, "_scratch", None), None
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)

    # ------------------------------------------------------------------ checkpoints
    def checkpoint(self) -> dict:
        """The FMU state, the held outputs and the recorded figures' samples.

        The FMU state is its serialized bytes when the FMU declares ``canSerializeFMUstate``
        (a checkpoint that can go to a file and into a new run); with only
        ``canGetAndSetFMUstate`` it is a handle that works in this process, on this plugin
        (kept until finalize; pickling it raises); without either, NotImplementedError.
        """
        info = self.fmu.info
        if not info.can_get_set_state:
            raise NotImplementedError(
                f"plugin '{self.name}': FMU {self.config.fmu} does not declare "
                "canGetAndSetFMUstate, so its state cannot be saved")
        handle = self.fmu.get_state()
        if info.can_serialize_state:
            try:
                state = {"fmu_bytes": self.fmu.serialize_state(handle)}
            finally:
                self.fmu.free_state(handle)
        else:
            self._handles.append(handle)
            state = {"fmu_handle": _StateHandle(self, handle)}
        state["held"] = {k: v.copy() for k, v in self._held.items()}
        state["time"] = self.fmu.time
        state["reported"] = [(t, list(v)) for t, v in self._reported]
        state["track"] = list(self._track)
        state["now"] = dict(self._now)
        return state

    def restore(self, state: dict) -> None:
        """Set the FMU back to a state of :meth:`checkpoint`."""
        if "fmu_bytes" in state:
            handle = self.fmu.deserialize_state(state["fmu_bytes"])
            try:
                self.fmu.set_state(handle)
            finally:
                self.fmu.free_state(handle)
        else:
            self.fmu.set_state(state["fmu_handle"].for_plugin(self))
        self._held = {k: v.copy() for k, v in state["held"].items()}
        self.fmu.time = state["time"]
        self._reported = [(t, list(v)) for t, v in state["reported"]]
        self._track = list(state["track"])
        self._now = dict(state["now"])


class _StateHandle:
    """An FMU state handle, valid only in the plugin (and FMU instance) that made it."""

    def __init__(self, plugin: FMUPlugin, handle):
        self.owner = (plugin.name, id(plugin.fmu))
        self.handle = handle
        self.fmu = plugin.config.fmu

    def for_plugin(self, plugin: FMUPlugin):
        if (plugin.name, id(plugin.fmu)) != self.owner:
            raise NotImplementedError(self._why(plugin.name))
        return self.handle

    def _why(self, name: str) -> str:
        return (f"plugin '{name}': FMU {self.fmu} does not declare canSerializeFMUstate, so "
                "its state can only be restored into the same FMU instance in this process "
                "(not written to a file or restored into a new run)")

    def __reduce__(self):
        raise NotImplementedError(self._why(self.owner[0]))
