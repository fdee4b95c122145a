"""A thin, faithful wrapper of ``jsbsim.FGFDMExec`` for free flight driven by external loads.

JSBSim integrates the rigid-body equations of motion; the loads come from outside (the aero
engine) through ``<external_reactions>``. The wrapper

- writes the aircraft definition of ``vortexhub.adapters.jsbsim_aircraft`` (mass, CG, inertia,
  optional ground contacts, one external force and moment in body axes at the body reference
  point) to a temporary folder;
- sets the initial conditions (``jsbsim_state.InitialState``: position, attitude, body or NED
  velocity, body rates);
- steps without lag (below); reads the state back in SI and our frames (``jsbsim_state.State``);
- validates every property name once, at setup, against JSBSim's own catalogue (a write to a
  misspelt property would silently create a new one), and keeps the nodes for the hot path.

Units: SI outside, slug / ft / lbf / inch inside JSBSim; every conversion factor is defined in
``jsbsim_aircraft.Units`` and nowhere else.

Frames (docs/design.md §4): ``N`` is the local North-East-Down frame of the start point, fixed
to the Earth; ``B`` is x forward, y right, z down, origin at the body reference point. JSBSim's
structural frame (x aft, y right, z up, inches) has its origin at the same reference point.
``position_N`` is the reference point relative to the start point, ``q_NB`` (scalar first)
rotates B vectors into N, ``euler`` are the 3-2-1 angles of ``q_NB``, ``omega_B`` is the rate of
B relative to N in B. With a round Earth, N is the start point's tangent frame, which differs
from JSBSim's local-horizon frame at the current position by the angle travelled over the Earth
(1.6e-4 rad per km).

Lag-free co-simulation step
---------------------------
``FGFDMExec::Run`` first integrates the state over dt with the accelerations computed at the end
of the previous frame, and only then evaluates forces and accelerations at the new state. A load
written at t_k would therefore only act over [t_{k+1}, t_{k+2}]. :meth:`JSBSimBody.step` makes a
load set at t_k act over [t_k, t_k+1]::

    if the loads changed since JSBSim last evaluated its forces:
        suspend_integration(); run(); resume_integration()   # dt = 0: no integration, no time
                                                              # advance; forces and accelerations
                                                              # re-evaluated at t_k, new loads
    run()                                                     # integrate [t_k, t_k+1] with them

Integrators (defaults chosen for a zero-order-hold load over the step): translational and
rotational rates by rectangular Euler (the exact integral of a load held over the step),
translational position by Adams-Bashforth 2 (exact for a constant acceleration once its one-step
history exists; JSBSim starts the history with the initial velocity, so the first step misses
``a dt^2 / 2``, a constant offset afterwards), rotational position by Buss' second-order method
(exact for a constant angular acceleration about a fixed axis).
"""

from __future__ import annotations

import difflib
import logging
import math
import shutil
import tempfile
import threading
import warnings
from collections import deque
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from vortexhub.adapters.jsbsim_aircraft import (
    ExistingAircraft,
    RigidBody,
    Units,
    aircraft_xml,
    prepare_aircraft,
)
from vortexhub.adapters.jsbsim_state import (
    InitialState,
    State,
    _cross,
    _euler_from_dcm,
    _quat_from_dcm,
)
from vortexhub.core.kinematics.frames import dcm_from_euler

__all__ = [
    "INTEGRATORS",
    "Integrators",
    "JSBSimBody",
    "JSBSimError",
]

log = logging.getLogger("vortexhub.adapters.jsbsim")


INTEGRATORS = {"none": 0, "euler": 1, "trapezoidal": 2, "ab2": 3, "ab3": 4, "ab4": 5,
               "buss1": 6, "buss2": 7, "local_linearization": 8, "ab5": 9}
_ROTATIONAL_ONLY = {"buss1", "buss2", "local_linearization"}


class JSBSimError(RuntimeError):
    """JSBSim refused a model, a property or an initial condition (with its log)."""


@dataclass(frozen=True)
class Integrators:
    """JSBSim integrator per state: names from :data:`INTEGRATORS`.

    Attributes
    ----------
    rotational_rate, translational_rate, rotational_position, translational_position : str
        ``simulation/integrator/{rate,position}/{rotational,translational}``.
    """

    rotational_rate: str = "euler"
    translational_rate: str = "euler"
    rotational_position: str = "buss2"
    translational_position: str = "ab2"

    def codes(self) -> dict[str, int]:
        """Property name -> JSBSim integer code; raises ``ValueError`` for a bad choice."""
        out = {}
        for key, kind, what in (("rotational_rate", "rate", "rotational"),
                                ("translational_rate", "rate", "translational"),
                                ("rotational_position", "position", "rotational"),
                                ("translational_position", "position", "translational")):
            name = getattr(self, key)
            if name not in INTEGRATORS:
                raise ValueError(f"integrator {key} = {name!r}: expected one of "
                                 f"{', '.join(INTEGRATORS)}")
            if name in _ROTATIONAL_ONLY and key != "rotational_position":
                raise ValueError(f"integrator {key} = {name!r}: JSBSim allows {name} only for "
                                 "the rotational position")
            out[f"simulation/integrator/{kind}/{what}"] = INTEGRATORS[name]
        return out


def _array(getter) -> np.ndarray:
    """A 3x3 matrix from a JSBSim getter, which builds a ``numpy.matrix`` (deprecated)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", PendingDeprecationWarning)
        return np.array(getter(), dtype=float)


class _CaptureLogger:
    """JSBSim's log, kept (last records) and forwarded to Python logging; one per thread."""

    _local = threading.local()

    @classmethod
    def install(cls):
        import jsbsim

        if getattr(cls._local, "logger", None) is None:
            class Logger(jsbsim.FGLogger):
                def __init__(self):
                    super().__init__()
                    self.records: deque[tuple[int, str]] = deque(maxlen=200)
                    self._level = 0
                    self._text: list[str] = []

                def set_level(self, level):
                    self._level, self._text = int(level), []

                def file_location(self, filename, line):
                    self._text.append(f"{filename}:{line}: ")

                def message(self, message):
                    self._text.append(message)

                def format(self, fmt):
                    pass

                def flush(self):
                    text = "".join(self._text).strip()
                    self._text = []
                    if text:
                        self.records.append((self._level, text))
                        log.log(logging.WARNING if self._level >= 3 else logging.DEBUG,
                                "JSBSim: %s", text)

            logger = Logger()
            jsbsim.set_logger(logger)
            cls._local.logger = logger
        return cls._local.logger


class JSBSimBody:
    """A rigid body flown by JSBSim under loads set from outside.

    Parameters
    ----------
    body : RigidBody or ExistingAircraft
        Mass properties (and optional ground contacts) of a generated aircraft, or an existing
        JSBSim aircraft (its own mass, contacts, propulsion and, unless switched off,
        aerodynamics; the bus loads act at its reference point).
    dt : float
        JSBSim's time step [s] (``set_dt``; ``simulation/dt`` is read-only).
    earth : {'flat', 'wgs84'}
        Flat non-rotating Earth (clean checks) or JSBSim's rotating WGS84 Earth.
    integrators : Integrators, optional
    workdir : path, optional
        Where to write the aircraft folder (default: a temporary folder removed by
        :meth:`close`).
    """

    FORCE = ("external_reactions/vh_force/x", "external_reactions/vh_force/y",
             "external_reactions/vh_force/z")
    MOMENT = ("external_reactions/vh_moment/l", "external_reactions/vh_moment/m",
              "external_reactions/vh_moment/n")

    def __init__(self, body: RigidBody, dt: float, earth: str = "flat",
                 integrators: Integrators | None = None, workdir: str | Path | None = None):

        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: expected a positive time step [s], got {dt}")
        self.body = body
        self.earth = earth
        self.integrators = integrators or Integrators()
        codes = self.integrators.codes()
        self._logger = _CaptureLogger.install()
        self._own_dir = workdir is None
        self.root = Path(tempfile.mkdtemp(prefix="vortexhub_jsbsim_") if workdir is None
                         else workdir)
        existing = isinstance(body, ExistingAircraft)  # its own file, the bus loads added
        name = body.model if existing else body.name
        if existing:
            ref_in = np.asarray(prepare_aircraft(body, self.root, earth))
            cg_in = self._load(name)
            if (isinstance(body.reference, str) and body.reference.upper() == "CG"
                    and not np.array_equal(cg_in, ref_in)):  # the CG with point masses, fuel
                ref_in = np.asarray(prepare_aircraft(replace(body, reference=tuple(cg_in)),
                                                     self.root, earth))
                cg_in = self._load(name)
        else:
            folder = self.root / "aircraft" / name
            folder.mkdir(parents=True, exist_ok=True)
            (folder / f"{name}.xml").write_text(aircraft_xml(body, earth))
            self._load(name)
        self._catalogue = {c.split(" (")[0]: c for c in self.fdm.get_property_catalog()}
        for name, code in codes.items():
            self._node(name, write=True).set_double_value(float(code))
        self.fdm["simulation/gravity-model"] = 0.0 if earth == "flat" else 1.0
        self.fdm.set_dt(dt)
        self.dt = float(dt)
        self._f_nodes = [self._node(n, write=True) for n in self.FORCE]
        self._m_nodes = [self._node(n, write=True) for n in self.MOMENT]
        self._node("external_reactions/vh_force/magnitude", write=True).set_double_value(1.0)
        self._node("external_reactions/vh_moment/magnitude-lbsft",
                   write=True).set_double_value(1.0)
        read = {"x": "position/ecef-x-ft", "y": "position/ecef-y-ft", "z": "position/ecef-z-ft",
                "u": "velocities/u-fps", "v": "velocities/v-fps", "w": "velocities/w-fps",
                "p": "velocities/p-rad_sec", "q": "velocities/q-rad_sec",
                "r": "velocities/r-rad_sec", "h": "position/h-sl-ft",
                "vt": "velocities/vt-fps", "alpha": "aero/alpha-rad", "beta": "aero/beta-rad",
                "rho": "atmosphere/rho-slugs_ft3", "g": "accelerations/gravity-ft_sec2",
                "t": "simulation/sim-time-sec"}
        self._r = {k: self._node(v) for k, v in read.items()}
        self._propagate = self.fdm.get_propagate()
        self._loads = np.zeros(6)
        self._evaluated = np.zeros(6)  # the loads JSBSim's forces were last evaluated with
        self._C_N_E = np.eye(3)
        self._r0_E = np.zeros(3)
        if existing:  # the CG at load relative to the reference point, in B
            d = cg_in - ref_in
            self.cg_B = np.array([-d[0], d[1], -d[2]]) * Units.M_PER_IN
        else:
            self.cg_B = np.asarray(body.cg_B, dtype=float)
        self._cg_offset = bool(np.any(self.cg_B != 0.0))
        self.initialized = False

    def _load(self, name: str) -> np.ndarray:
        """A fresh FGFDMExec on ``self.root`` with the model ``name`` loaded; returns the CG
        in the structural frame [in] (an existing aircraft: after a first ``run_ic``, which
        computes the mass balance with point masses and fuel)."""
        import jsbsim

        folder = self.root / "aircraft" / name
        jsbsim.FGJSBBase().debug_lvl = 0  # no banner, no echo of the files
        self.fdm = jsbsim.FGFDMExec(str(self.root))
        self.fdm.set_debug_level(0)
        self.fdm.disable_output()
        try:
            loaded = self.fdm.load_model(name)
        except jsbsim.BaseError as exc:
            raise JSBSimError(f"JSBSim could not load the model {folder}: {exc}\n"
                              + self._log_tail()) from exc
        if not loaded:
            raise JSBSimError(f"JSBSim could not load the model {folder}:\n"
                              + self._log_tail())
        if isinstance(self.body, ExistingAircraft):
            self.fdm.run_ic()
        return _array(self.fdm.get_mass_balance().get_xyz_cg).reshape(3)

    # ----------------------------------------------------------------------------- properties
    def _log_tail(self, n: int = 20) -> str:
        return "\n".join(text for _, text in list(self._logger.records)[-n:])

    def _node(self, name: str, write: bool = False):
        """The property node ``name``, which must exist already (and be writable if asked)."""
        import jsbsim

        if name not in self._catalogue:
            near = difflib.get_close_matches(name, list(self._catalogue), n=3)
            hint = f"; did you mean {', '.join(near)}?" if near else ""
            raise JSBSimError(f"JSBSim has no property '{name}'{hint}")
        node = self.fdm.get_property_manager().get_node(name, False)
        if write and not node.get_attribute(jsbsim.Attribute.WRITE):
            raise JSBSimError(f"JSBSim property '{name}' is read-only")
        return node

    def get(self, name: str) -> float:
        """Read any existing property (validated name; JSBSim units)."""
        return self._node(name).get_double_value()

    def set(self, name: str, value: float) -> None:
        """Write any existing writable property (validated name; JSBSim units)."""
        self._node(name, write=True).set_double_value(float(value))

    # ----------------------------------------------------------------------------- lifecycle
    def initialize(self, ic: InitialState) -> State:
        """Apply the initial conditions (``run_ic``) and return the state at t = 0."""
        if self.earth == "flat" and (ic.latitude != 0.0 or ic.longitude != 0.0):
            raise ValueError("initial state: the flat Earth starts at latitude 0, longitude 0")
        f = self.fdm
        C_NB = dcm_from_euler(np.asarray(ic.euler, dtype=float))
        # the IC's velocity is that of the CG; ours may be given for the CG in B or in N
        values = {"ic/lat-geod-rad": ic.latitude, "ic/long-gc-rad": ic.longitude,
                  "ic/h-sl-ft": ic.altitude / Units.M_PER_FT,
                  "ic/phi-rad": ic.euler[0], "ic/theta-rad": ic.euler[1],
                  "ic/psi-true-rad": ic.euler[2]}
        v_B = np.zeros(3)
        if ic.v_B is not None:
            v_B = np.asarray(ic.v_B, dtype=float)
        elif ic.v_N is not None:
            v_B = C_NB.T @ np.asarray(ic.v_N, dtype=float)
        for k, v in zip(("ic/u-fps", "ic/v-fps", "ic/w-fps"), v_B / Units.M_PER_FT,
                        strict=True):
            values[k] = v
        for k, v in zip(("ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec"), ic.omega_B,
                        strict=True):
            values[k] = v
        for k, v in values.items():
            self._node(k, write=True).set_double_value(float(v))
        self._write_loads(np.zeros(6))
        self._loads[:] = 0.0
        if not f.run_ic():
            raise JSBSimError("JSBSim refused the initial conditions:\n" + self._log_tail())
        self._evaluated[:] = 0.0
        # the start frame N: the local NED frame at the start point, fixed to the Earth
        C_B_E = _array(self._propagate.get_Tec2b)
        C_B_L = _array(self._propagate.get_Tl2b)
        self._C_N_E = C_B_L.T @ C_B_E
        self._r0_E = np.zeros(3)
        self._r0_E = self._reference_point_E(C_B_E)
        self.initialized = True
        s = self.state()
        want_v = C_NB @ (v_B - np.cross(np.asarray(ic.omega_B, dtype=float), self.cg_B))
        if (np.abs(s.euler - np.asarray(ic.euler)).max() > 1e-9
                or np.abs(s.v_N - want_v).max() > 1e-9 * max(1.0, np.abs(want_v).max())):
            raise JSBSimError(f"JSBSim's initial state differs from the request: euler "
                              f"{s.euler} vs {ic.euler}, v_N {s.v_N} vs {want_v}")
        return s

    def set_loads(self, force_B, moment_B) -> None:
        """Loads for the next step, held over it (zero-order hold).

        Parameters
        ----------
        force_B : array_like (3,)
            Total external force in B [N] (gravity excluded: JSBSim adds it).
        moment_B : array_like (3,)
            Total external moment about the body reference point, in B [N m]; JSBSim moves it
            to the CG (the force acts at the reference point).
        """
        loads = np.concatenate([np.asarray(force_B, dtype=float).reshape(3),
                                np.asarray(moment_B, dtype=float).reshape(3)])
        if not np.all(np.isfinite(loads)):
            raise ValueError(f"loads must be finite: force_B {loads[:3]}, moment_B {loads[3:]}")
        self._loads = loads
        self._write_loads(loads)

    def _write_loads(self, loads: np.ndarray) -> None:
        values = loads.tolist()
        for node, v in zip(self._f_nodes, values[:3], strict=True):
            node.set_double_value(v / Units.N_PER_LBF)
        for node, v in zip(self._m_nodes, values[3:], strict=True):
            node.set_double_value(v / Units.NM_PER_LBFFT)

    def set_dt(self, dt: float) -> None:
        """Change JSBSim's time step [s] (``simulation/dt`` itself is read-only)."""
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt: expected a positive time step [s], got {dt}")
        self.fdm.set_dt(float(dt))
        self.dt = float(dt)

    def step(self, substeps: int = 1) -> State:
        """Advance ``substeps`` JSBSim frames of ``dt`` with the loads set last (lag-free)."""
        if not self.initialized:
            raise JSBSimError("call initialize() before step()")
        f = self.fdm
        if not np.array_equal(self._loads, self._evaluated):
            f.suspend_integration()
            f.run()
            f.resume_integration()
            self._evaluated = self._loads.copy()
        for _ in range(substeps):
            if not f.run():
                raise JSBSimError("JSBSim stopped the run:\n" + self._log_tail())
        return self.state()

    # ----------------------------------------------------------------------------- read-back
    def _reference_point_E(self, C_B_E: np.ndarray) -> np.ndarray:
        r = self._r
        p_E = np.array([r["x"].get_double_value(), r["y"].get_double_value(),
                        r["z"].get_double_value()]) * Units.M_PER_FT
        if self._cg_offset:
            p_E -= C_B_E.T @ self.cg_B
        return p_E - self._r0_E

    def state(self) -> State:
        """The current state, in SI and our frames."""
        r = self._r
        C_B_E = _array(self._propagate.get_Tec2b)
        C_NB = self._C_N_E @ C_B_E.T
        ft = Units.M_PER_FT
        v_B = np.array([r["u"].get_double_value() * ft, r["v"].get_double_value() * ft,
                        r["w"].get_double_value() * ft])
        omega_B = np.array([r["p"].get_double_value(), r["q"].get_double_value(),
                            r["r"].get_double_value()])
        position_N = self._C_N_E @ self._reference_point_E(C_B_E)
        altitude = r["h"].get_double_value() * ft
        if self._cg_offset:
            v_N = C_NB @ (v_B - _cross(omega_B, self.cg_B))
            altitude += float(C_NB[2] @ self.cg_B)
        else:
            v_N = C_NB @ v_B
        c = C_NB.tolist()
        vn, ve, vd = v_N.tolist()
        return State(
            t=r["t"].get_double_value(),
            position_N=position_N,
            v_N=v_N,
            v_B=v_B,
            q_NB=_quat_from_dcm(c),
            euler=_euler_from_dcm(c),
            omega_B=omega_B,
            altitude=altitude,
            airspeed=r["vt"].get_double_value() * ft,
            alpha=r["alpha"].get_double_value(),
            beta=r["beta"].get_double_value(),
            gamma=math.atan2(-vd, math.hypot(vn, ve)),
            rho=r["rho"].get_double_value() * Units.KGM3_PER_SLUGFT3,
            g=r["g"].get_double_value() * ft,
        )

    def mass_properties(self) -> tuple[float, np.ndarray]:
        """Mass [kg] and inertia tensor about the CG in B [kg m^2] as JSBSim holds them."""
        mb = self.fdm.get_mass_balance()
        return (self.get("inertia/mass-slugs") * Units.KG_PER_SLUG,
                _array(mb.get_J) * Units.KGM2_PER_SLUGFT2)

    def close(self) -> None:
        """Release JSBSim and remove the temporary aircraft folder."""
        self.fdm = None
        self._r = {}
        if self._own_dir:
            shutil.rmtree(self.root, ignore_errors=True)
