"""Check-time warnings: settings that are valid but will have no effect in this scenario.

:func:`scenario_warnings` looks at a validated :class:`~vortexhub.core.config.model.Scenario`
(nothing is instantiated or run) for an output rate set for a writer that is not there:

- ``engine.particles_every`` given, but no plugin records the particle field
  (``aero/particles``): the MCAP logger is off or excludes it, and there is no VTK writer
  with ``particles: true`` and no ring monitor;
- a ``vtk`` writer, but nothing publishes what it writes (``aero/particles``,
  ``aero/lifting_lines_N``: no ``engine:`` block and no plugin that may publish them);
- a rotor that turns more than :data:`MAX_ROTOR_STEP_DEG` per engine step at its system's
  rpm at t = 0 (the blade-element inflow, the wake's helix and the trailing particles' spacing
  degrade: the rotor scenarios use 10°; a typo in ``run.dt`` shows up here);
- a wing that travels more than :data:`MAX_CHORDS_PER_STEP` mean chords per engine step at
  the speed of ``engine.state.v_N`` (or ``reference_speed``) relative to ``freestream_N``
  (the swept wing uses 1/4; ``dt: 10`` on it is 1000 chords), the step being ``run.dt``
  times the engine plugin's period;
- a fixed core size ``engine.wake.sigma`` wider than :data:`MAX_SIGMA_CHORDS` mean chords of
  a shedding surface (the near wake is smeared over the wing), or narrower than
  :data:`MIN_OVERLAP` times the spacing of the particles it sheds at that speed,
  ``speed * dt / p_per_step`` (the cores do not overlap: the wake is not a sheet; the
  packaged wings use overlap 2);
- a surface of more than :data:`MAX_ELEMENTS` lattice elements (``n_span * n_chord``; the
  dense solve holds 8 n^2 bytes and costs n^3: 2 000 000 spanwise elements is 32 TB);
- a particle budget (``vpm.max_particles``) whose buffer, at :data:`BYTES_PER_PARTICLE`, would
  take more than half this machine's memory, and a wake that sheds more particles over the
  run than the budget (at least ``(n_span + 1) p_per_step`` trailing particles per shedding
  surface and step, without ``wake.max_length``): the run would stop at the cap.

Which packaged plugins read or publish the particle field is known here by class name (core
does not import plugins); a plugin from outside ``vortexhub.plugins`` may read or publish
anything, so it silences the warning.
"""

from __future__ import annotations

import fnmatch
from typing import Any

__all__ = ["scenario_warnings"]

PARTICLES = "aero/particles"
_PACKAGED = "vortexhub.plugins."
_LOGGER = "vortexhub.plugins.mcap.logger.McapLogger"
_VTK = "vortexhub.plugins.vtk.writer.VtkWriter"
_RINGS = "vortexhub.plugins.monitors.vortex_rings.VortexRingMonitor"
_REPLAY = "vortexhub.plugins.replay.player."  # publishes recorded signals
#: Largest rotor turn per engine step that is not warned about [deg].
MAX_ROTOR_STEP_DEG = 20.0
#: Largest travel per engine step that is not warned about [mean chords].
MAX_CHORDS_PER_STEP = 1.0
#: Largest fixed core size of the shed particles that is not warned about [mean chords].
MAX_SIGMA_CHORDS = 1.0
#: Smallest fixed core size that is not warned about [spacings of the shed particles].
MIN_OVERLAP = 1.0
#: Largest lattice of one surface that is not warned about [elements].
MAX_ELEMENTS = 20_000
#: Memory per particle of the field with the solver's work arrays [bytes] (the buffer's
#: 225 B/particle, its doubling and the evaluator's arrays).
BYTES_PER_PARTICLE = 600


def _qualname(cls: type) -> str:
    return f"{cls.__module__}.{cls.__qualname__}"


def _logs(config: Any, name: str) -> bool:
    """Whether an MCAP logger config selects signal ``name``."""
    include = getattr(config, "include", ["*"])
    exclude = getattr(config, "exclude", [])
    return (any(fnmatch.fnmatchcase(name, p) for p in include)
            and not any(fnmatch.fnmatchcase(name, p) for p in exclude))


def _reads_particles(cls: type, config: Any) -> bool:
    """Whether a plugin records or uses ``aero/particles`` (True for a foreign plugin)."""
    qual = _qualname(cls)
    if qual == _LOGGER:
        return _logs(config, PARTICLES)
    if qual == _VTK:
        return bool(getattr(config, "particles", True))
    if qual == _RINGS:
        return True
    return not qual.startswith(_PACKAGED)


def _may_publish_aero(cls: type, key_path: str) -> bool:
    """Whether a plugin may publish the engine's particle field or lifting lines."""
    qual = _qualname(cls)
    return key_path == "engine" or qual.startswith(_REPLAY) or not qual.startswith(_PACKAGED)


def scenario_warnings(scenario: Any) -> list[str]:
    """Warnings for settings of a validated scenario that will have no effect.

    Parameters
    ----------
    scenario : vortexhub.core.config.model.Scenario
        The result of :func:`vortexhub.core.config.load_scenario`.

    Returns
    -------
    list of str
        One line per warning, ``<file>: <key path>: what has no effect and why``; empty if
        none. They do not stop a run (``vortexhub check`` and ``run`` print them).
    """
    out: list[str] = []
    entries = list(scenario.plugins.values())
    engine = scenario.engine
    if engine is not None and "particles_every" in getattr(engine, "model_fields_set", ()):
        if not any(_reads_particles(e.cls, e.config) for e in entries if e.key_path != "engine"):
            out.append(f"{scenario.file}: engine.particles_every: no plugin records the particle "
                       f"field ({PARTICLES}): the log is off or excludes it, and there is no "
                       "vtk writer with particles: true; the setting has no effect")
    if not any(_may_publish_aero(e.cls, e.key_path) for e in entries):
        for e in entries:
            if _qualname(e.cls) == _VTK:
                out.append(f"{scenario.file}: {e.key_path}: the vtk writer has nothing to write: "
                           f"no plugin publishes {PARTICLES} or aero/lifting_lines_N (the aero "
                           "engine does: add an engine: block)")
    out += _rotor_step_warnings(scenario)
    out += _wing_warnings(scenario)
    return out


def _mean_chord(sc: Any) -> float | None:
    """Mean chord of a surface config [m] (None where the geometry does not say)."""
    if getattr(sc, "planform", None) is not None:
        return 0.25 * 3.141592653589793 * float(sc.planform.root_chord)  # elliptic
    if getattr(sc, "sections", None):
        return sum(float(s.chord) for s in sc.sections) / len(sc.sections)
    if getattr(sc, "chord", None) is not None:
        return float(sc.chord) * (1.0 + float(sc.taper)) / 2.0
    return None


def _memory_bytes() -> int | None:
    import os

    try:
        return int(os.sysconf("SC_PHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return None


def _wing_warnings(scenario: Any) -> list[str]:
    """Step travel, element counts and the particle budget (module docstring)."""
    engine = scenario.engine
    vehicle = getattr(engine, "vehicle", None) if engine is not None else None
    if vehicle is None:
        return []
    period = _engine_period(scenario)
    dt = float(scenario.run.dt) * period
    rel = [a - b for a, b in zip(engine.state.v_N, engine.freestream_N, strict=True)]
    speed = max(sum(c * c for c in rel) ** 0.5, float(engine.reference_speed or 0.0))
    f, out, shed = scenario.file, [], 0
    for name, sc in vehicle.surfaces.items():
        key = f"engine.vehicle.surfaces.{name}"
        chord = _mean_chord(sc)
        if chord and speed * dt > MAX_CHORDS_PER_STEP * chord:
            out.append(f"{f}: {key}: travels {speed * dt / chord:.3g} mean chords per step "
                       f"({speed:g} m/s x dt {dt:g} s, chord {chord:.4g} m); more than "
                       f"{MAX_CHORDS_PER_STEP:g} makes the wake and the unsteady loads "
                       "meaningless (the swept wing uses 1/4: check run.dt)")
        out += _core_warnings(f, key, engine.wake, chord, speed, dt, sc)
        n = int(sc.n_span) * int(sc.n_chord)
        if n > MAX_ELEMENTS:
            out.append(f"{f}: {key}: {n:,} lattice elements (n_span x n_chord); the dense "
                       f"solve holds {8.0 * n * n / 1e9:.3g} GB and grows as n^3 (more than "
                       f"{MAX_ELEMENTS:,} is far beyond what a wake resolves)")
        if getattr(sc, "shed_wake", True):
            shed += (int(sc.n_span) + 1) * int(engine.wake.p_per_step)
    budget = int(engine.vpm.max_particles)
    memory = _memory_bytes()
    if memory and budget * BYTES_PER_PARTICLE > memory / 2:
        out.append(f"{f}: engine.vpm.max_particles: {budget:,} particles take about "
                   f"{budget * BYTES_PER_PARTICLE / 1e9:.3g} GB at full size, more than half "
                   f"this machine's {memory / 1e9:.3g} GB")
    steps = int(scenario.run.n_steps) // period
    if shed and engine.wake.max_length is None and shed * steps > budget:
        out.append(f"{f}: engine.vpm.max_particles: the wings shed at least {shed:,} "
                   f"particles per step, {shed * steps:,} over {steps:,} steps: the run "
                   f"stops when the field reaches the budget of {budget:,} (raise it, or "
                   "give wake.max_length)")
    return out


def _engine_period(scenario: Any) -> int:
    """The engine plugin's period [ticks]: the plugin made from the ``engine:`` block is named
    ``aero`` (``use: engine``)."""
    entry = next((e for e in scenario.plugins.values() if getattr(e, "use", None) == "engine"),
                 scenario.plugins.get("aero"))
    return int(getattr(entry, "period", 1) or 1)


def _core_warnings(f: Any, key: str, wake: Any, chord: float | None, speed: float, dt: float,
                   sc: Any) -> list[str]:
    """A fixed ``wake.sigma`` against one shedding surface's chord and particle spacing."""
    sigma = getattr(wake, "sigma", None)
    if sigma is None or not getattr(sc, "shed_wake", True):
        return []
    out = []
    if chord and sigma > MAX_SIGMA_CHORDS * chord:
        out.append(f"{f}: engine.wake.sigma: cores of {sigma:g} m are {sigma / chord:.3g} mean "
                   f"chords of {key} ({chord:.4g} m); more than {MAX_SIGMA_CHORDS:g} smears "
                   "the near wake over the wing")
    spacing = speed * dt / int(wake.p_per_step)
    if spacing > 0.0 and sigma < MIN_OVERLAP * spacing:
        out.append(f"{f}: engine.wake.sigma: cores of {sigma:g} m are {sigma / spacing:.3g} "
                   f"times the spacing of the particles {key} sheds ({spacing:.4g} m = "
                   f"{speed:g} m/s x dt {dt:g} s / p_per_step {int(wake.p_per_step)}); below "
                   f"{MIN_OVERLAP:g} the cores do not overlap and the wake is no sheet (the "
                   "packaged wings use overlap 2: raise sigma or p_per_step, or lower run.dt)")
    return out


def _published_rpm(scenario: Any) -> dict[str, Any]:
    """Rotor-system speed functions that a prescribed plugin publishes (they win over the
    vehicle file's own ``rpm``), by system name."""
    out = {}
    for entry in scenario.plugins.values():
        functions = getattr(getattr(entry, "config", None), "functions", None)
        rpm = getattr(functions, "rpm", None)
        if isinstance(rpm, dict):
            out.update(rpm)
    return out


def _rotor_step_warnings(scenario: Any) -> list[str]:
    """Rotors that turn more than MAX_ROTOR_STEP_DEG per engine step (module docstring)."""
    engine = scenario.engine
    vehicle = getattr(engine, "vehicle", None) if engine is not None else None
    if vehicle is None or not vehicle.rotors:
        return []
    dt = float(scenario.run.dt) * _engine_period(scenario)
    published = _published_rpm(scenario)
    out = []
    for name, rc in vehicle.rotors.items():
        fn = published.get(rc.system, vehicle.rotor_systems[rc.system].rpm)
        if fn is None:
            continue
        step_deg = abs(float(fn.value(0.0))) * 360.0 / 60.0 * dt
        if step_deg > MAX_ROTOR_STEP_DEG:
            out.append(f"{scenario.file}: engine.vehicle.rotors.{name}: turns {step_deg:.1f} deg "
                       f"per step (rpm {float(fn.value(0.0)):g} at t = 0, dt {dt:g} s); more "
                       f"than {MAX_ROTOR_STEP_DEG:g} deg degrades the blade loads and the wake "
                       "(the rotor scenarios use 10 deg: dt = 1/(36 n))")
    return out
