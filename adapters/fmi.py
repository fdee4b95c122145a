"""A thin wrapper of FMI 2.0 and FMI 3.0 co-simulation FMUs over fmpy.

It mirrors the FMI calls (``setup_experiment``, ``enter/exit_initialization_mode``, ``do_step``,
``get/set_fmu_state`` ...) and adds only what every caller needs:

- variables by name, through value references cached at open;
- every FMI status checked in one place, :meth:`FMU._call`: a status above warning becomes an
  :class:`FMIError` naming the FMU instance, the FMI function and the status, with the FMU's
  last log message;
- the FMU's log messages routed to Python logging (logger ``vortexhub.fmu.<instance>``);
- a request to terminate (FMI 2: ``fmi2Discard`` from ``fmi2DoStep`` with the ``fmi2Terminated``
  status true; FMI 3: ``terminateSimulation`` or an early return) reported as a
  :class:`StepResult`, never as an error.

It knows nothing of the bus. Time is in seconds here (FMI's own unit). The model description
(:class:`ModelInfo`, :class:`Variable`) is read in :mod:`vortexhub.adapters.fmi_model`.
"""

from __future__ import annotations

import logging
import shutil
from ctypes import byref
from dataclasses import dataclass
from pathlib import Path

from vortexhub.adapters.fmi_model import (  # noqa: F401 - re-exported
    _FMI2_TYPES,
    _FMI3_TYPES,
    BUS_TYPES,
    INTEGER_TYPES,
    REAL_TYPES,
    ModelInfo,
    UnitDefinition,
    Variable,
    model_info,
    read_model_info,
)

STATUS_NAMES = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")
_LOG_LEVELS = (logging.INFO, logging.WARNING, logging.WARNING, logging.ERROR, logging.CRITICAL,
               logging.INFO)
class FMIError(RuntimeError):
    """An FMI function returned a status above warning.

    Parameters
    ----------
    fmu : str
        Instance name of the FMU.
    function : str
        FMI function (``fmi2DoStep``).
    status : int
        FMI status code (3 = error, 4 = fatal ...).
    message : str
        The FMU's last log message, if any.
    """

    def __init__(self, fmu: str, function: str, status: int, message: str = ""):
        self.fmu = fmu
        self.function = function
        self.status = status
        self.status_name = STATUS_NAMES[status] if 0 <= status < len(STATUS_NAMES) else \
            f"illegal status {status}"
        self.fmu_message = message
        text = f"FMU '{fmu}': {function} returned {self.status_name}"
        super().__init__(f"{text}: {message}" if message else text)


@dataclass(frozen=True)
class StepResult:
    """Outcome of :meth:`FMU.do_step`.

    Attributes
    ----------
    terminate : bool
        The FMU asks to end the simulation.
    time : float
        Time reached [s] (the last successful time when it returned early).
    message : str
        The FMU's last log message of the step (its reason when it terminates).
    """

    terminate: bool
    time: float
    message: str = ""


class FMU:
    """One instance of a co-simulation FMU.

    Parameters
    ----------
    path : path
        The ``.fmu`` file (or an extracted folder).
    instance_name : str, optional
        Name of the instance (default: the model identifier); names the logger and the errors.
    logger : logging.Logger, optional
        Where the FMU's log messages go (default ``vortexhub.fmu.<instance_name>``).
    logging_on : bool
        Ask the FMU for its debug messages too (routed at INFO level).

    Notes
    -----
    Call order: ``setup_experiment`` → ``enter_initialization_mode`` → set parameters and inputs
    → ``exit_initialization_mode`` → (``set_*``, ``do_step``, ``get_*``)* → ``terminate`` →
    ``free``. Parameters may also be set before ``enter_initialization_mode``.
    """

    def __init__(self, path: str | Path, instance_name: str | None = None,
                 logger: logging.Logger | None = None, logging_on: bool = True):
        import fmpy
        from fmpy import read_model_description

        self.path = Path(path)
        if not self.path.exists():
            raise FileNotFoundError(f"FMU not found: {self.path}")
        self._md = read_model_description(str(self.path), validate=True)
        self.info = model_info(self._md, str(self.path))
        self.name = instance_name or self.info.model_identifier
        self.log = logger or logging.getLogger(f"vortexhub.fmu.{self.name}")
        self._messages: list[tuple[int, str]] = []
        self._unzipdir = None
        if self.path.is_dir():
            unzipdir = str(self.path)
        else:
            unzipdir = self._unzipdir = fmpy.extract(str(self.path))
        self._vr_cache: dict[tuple[str, ...], tuple[str, list[int]]] = {}
        self._experiment: tuple[float | None, float, float | None] = (None, 0.0, None)
        self._instantiated = False
        self.time = 0.0
        """Current time of the FMU [s] (start time, then the end of the last step)."""
        kwargs = dict(guid=self._md.guid, modelIdentifier=self.info.model_identifier,
                      unzipDirectory=unzipdir, instanceName=self.name)
        try:
            if self.info.fmi_version == 2:
                self._fmu = self._instantiate2(kwargs, logging_on)
            else:
                self._fmu = self._instantiate3(kwargs, logging_on)
        except Exception:
            self._cleanup()
            raise
        self._instantiated = True

    # ------------------------------------------------------------------ instantiation, logging
    def _instantiate2(self, kwargs: dict, logging_on: bool):
        from fmpy import calloc, free
        from fmpy.fmi2 import (
            FMU2Slave,
            fmi2CallbackAllocateMemoryTYPE,
            fmi2CallbackFreeMemoryTYPE,
            fmi2CallbackFunctions,
            fmi2CallbackLoggerTYPE,
        )

        fmu = FMU2Slave(**kwargs)
        cb = fmi2CallbackFunctions()
        cb.logger = fmi2CallbackLoggerTYPE(self._log_fmi2)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        try:  # the native proxy formats the variadic arguments of the FMI 2 logger
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(byref(cb))
        except Exception as exc:  # noqa: BLE001 - messages then arrive unformatted
            self.log.debug("fmpy logger proxy unavailable: %s", exc)
        self._callbacks = cb
        self._call(fmu.instantiate, "fmi2Instantiate", callbacks=cb, loggingOn=logging_on)
        return fmu

    def _instantiate3(self, kwargs: dict, logging_on: bool):
        from fmpy.fmi3 import FMU3Slave

        fmu = FMU3Slave(**kwargs)
        self._call(fmu.instantiate, "fmi3InstantiateCoSimulation", loggingOn=logging_on,
                   earlyReturnAllowed=False, logMessage=self._log_fmi3)
        return fmu

    def _log_fmi2(self, env, instance_name, status, category, message) -> None:
        self._route(status, category, message)

    def _log_fmi3(self, env, status, category, message) -> None:
        self._route(status, category, message)

    def _route(self, status: int, category: bytes | None, message: bytes | None) -> None:
        text = (message or b"").decode("utf-8", "replace")
        cat = (category or b"").decode("utf-8", "replace")
        self._messages.append((int(status), text))
        del self._messages[:-20]
        level = _LOG_LEVELS[status] if 0 <= status < len(_LOG_LEVELS) else logging.ERROR
        self.log.log(level, "[%s] %s: %s", cat, self.name, text)

    def last_message(self, min_status: int = 0) -> str:
        """The FMU's last log message with at least ``min_status`` ('' if none)."""
        for status, text in reversed(self._messages):
            if status >= min_status:
                return text
        return ""

    # ------------------------------------------------------------------ the one status check
    def _call(self, method, function: str, *args, **kwargs):
        """Call an fmpy method; turn a failed FMI status into :class:`FMIError`."""
        from fmpy.fmi1 import FMICallException

        try:
            return method(*args, **kwargs)
        except FMICallException as exc:
            raise FMIError(self.name, exc.function, exc.status,
                           self.last_message(min_status=2) or self.last_message()) from exc
        except Exception as exc:
            if "Instantiate" not in function:
                raise
            # fmpy raises a plain Exception when fmiXInstantiate returns NULL
            raise FMIError(self.name, function, 3, self.last_message(min_status=2) or
                           f"{type(exc).__name__}: {exc}") from exc

    # ------------------------------------------------------------------ lifecycle
    def setup_experiment(self, start_time: float = 0.0, stop_time: float | None = None,
                         tolerance: float | None = None) -> None:
        """Start time [s], optional stop time [s] and relative tolerance."""
        self._experiment = (tolerance, float(start_time), stop_time)
        self.time = float(start_time)
        if self.info.fmi_version == 2:
            self._call(self._fmu.setupExperiment, "fmi2SetupExperiment", tolerance=tolerance,
                       startTime=start_time, stopTime=stop_time)

    def enter_initialization_mode(self) -> None:
        """Enter initialisation mode (FMI 3: with the experiment set up before)."""
        if self.info.fmi_version == 2:
            self._call(self._fmu.enterInitializationMode, "fmi2EnterInitializationMode")
        else:
            tol, t0, t_stop = self._experiment
            self._call(self._fmu.enterInitializationMode, "fmi3EnterInitializationMode",
                       tolerance=tol, startTime=t0, stopTime=t_stop)

    def exit_initialization_mode(self) -> None:
        """Leave initialisation mode (FMI 3 co-simulation then is in step mode)."""
        self._call(self._fmu.exitInitializationMode, self._fn("ExitInitializationMode"))

    def do_step(self, t: float, h: float) -> StepResult:
        """Advance from ``t`` to ``t + h`` [s]; a termination request is returned, not raised."""
        self._messages.clear()
        if self.info.fmi_version == 3:
            _, terminate, early, last_t = self._call(self._fmu.doStep, "fmi3DoStep", t, h)
            if terminate or early:
                why = self.last_message() or ("terminateSimulation" if terminate else
                                              "returned early")
                self.time = float(last_t)
                return StepResult(True, self.time, why)
            self.time = t + h
            return StepResult(False, self.time, self.last_message())
        from fmpy.fmi2 import fmi2Discard, fmi2LastSuccessfulTime, fmi2Terminated

        try:
            self._call(self._fmu.doStep, "fmi2DoStep", t, h)
        except FMIError as exc:
            if exc.status != fmi2Discard:
                raise
            terminated = self._call(self._fmu.getBooleanStatus, "fmi2GetBooleanStatus",
                                    fmi2Terminated)
            if not terminated:
                raise
            last_t = self._call(self._fmu.getRealStatus, "fmi2GetRealStatus",
                                fmi2LastSuccessfulTime)
            self.time = float(last_t)
            return StepResult(True, self.time, self.last_message() or "fmi2Terminated")
        self.time = t + h
        return StepResult(False, self.time, self.last_message())

    def terminate(self) -> None:
        """End the simulation of this instance (values stay readable)."""
        self._call(self._fmu.terminate, self._fn("Terminate"))

    def free(self) -> None:
        """Free the instance, unload the library and remove the extracted files (idempotent)."""
        if self._instantiated:
            self._instantiated = False
            try:
                self._fmu.freeInstance()
            finally:
                self._cleanup()

    def _cleanup(self) -> None:
        if self._unzipdir is not None:
            shutil.rmtree(self._unzipdir, ignore_errors=True)
            self._unzipdir = None

    def __enter__(self) -> FMU:
        return self

    def __exit__(self, *exc) -> None:
        self.free()

    def _fn(self, stem: str) -> str:
        return f"fmi{self.info.fmi_version}{stem}"

    # ------------------------------------------------------------------ values by name
    def _refs(self, names: tuple[str, ...]) -> tuple[str, list[int], int]:
        """(FMI type, value references, number of values) of variables of one type; cached.

        An FMI 3 array variable counts its :attr:`Variable.size` values (row-major).
        """
        hit = self._vr_cache.get(names)
        if hit is not None:
            return hit
        unknown = [n for n in names if n not in self.info.variables]
        if unknown:
            raise KeyError(f"FMU '{self.name}' has no variable {', '.join(map(repr, unknown))}")
        table = _FMI2_TYPES if self.info.fmi_version == 2 else _FMI3_TYPES
        types = {table.get(self.info.variables[n].type, "?") for n in names}
        if len(types) != 1 or "?" in types:
            raise TypeError(f"FMU '{self.name}': variables {list(names)} have types {types}; "
                            "get/set one FMI type at a time")
        variables = [self.info.variables[n] for n in names]
        hit = (types.pop(), [v.vr for v in variables], sum(v.size for v in variables))
        self._vr_cache[names] = hit
        return hit

    def get(self, names: tuple[str, ...] | list[str]) -> list:
        """Values of variables of one type (floats, ints or bools), arrays flattened."""
        names = tuple(names)
        kind, vrs, count = self._refs(names)
        if count == len(vrs):
            return self._call(getattr(self._fmu, f"get{kind}"), self._fn(f"Get{kind}"), vrs)
        return self._call(getattr(self._fmu, f"get{kind}"), self._fn(f"Get{kind}"), vrs,
                          nValues=count)

    def set(self, names: tuple[str, ...] | list[str], values) -> None:
        """Set variables of one type (an array's values flattened, row-major, in order)."""
        names = tuple(names)
        kind, vrs, count = self._refs(names)
        values = list(values)
        if len(values) != count:
            raise ValueError(f"FMU '{self.name}': {len(names)} variables of {count} values but "
                             f"{len(values)} values given")
        self._call(getattr(self._fmu, f"set{kind}"), self._fn(f"Set{kind}"), vrs, values)

    def get_real(self, names) -> list[float]:
        """Values of real variables (``Real`` / ``Float64``)."""
        return [float(v) for v in self.get(names)]

    def set_real(self, names, values) -> None:
        """Set real variables."""
        self.set(names, [float(v) for v in values])

    def get_integer(self, names) -> list[int]:
        """Values of integer variables."""
        return [int(v) for v in self.get(names)]

    def set_integer(self, names, values) -> None:
        """Set integer variables."""
        self.set(names, [int(v) for v in values])

    def get_boolean(self, names) -> list[bool]:
        """Values of boolean variables."""
        return [bool(v) for v in self.get(names)]

    def set_boolean(self, names, values) -> None:
        """Set boolean variables."""
        self.set(names, [bool(v) for v in values])

    # ------------------------------------------------------------------ FMU state
    def get_state(self):
        """A handle to a copy of the FMU's state (free it with :meth:`free_state`)."""
        self._need("can_get_set_state", "get the FMU state")
        return self._call(self._fmu.getFMUState, self._fn("GetFMUState" if self._v3 else
                                                          "GetFMUstate"))

    def set_state(self, state) -> None:
        """Restore a state handle from :meth:`get_state` or :meth:`deserialize_state`."""
        self._need("can_get_set_state", "set the FMU state")
        self._call(self._fmu.setFMUState, self._fn("SetFMUState" if self._v3 else "SetFMUstate"),
                   state)

    def free_state(self, state) -> None:
        """Free a state handle."""
        self._call(self._fmu.freeFMUState,
                   self._fn("FreeFMUState" if self._v3 else "FreeFMUstate"), state)

    def serialize_state(self, state) -> bytes:
        """The bytes of a state handle."""
        self._need("can_serialize_state", "serialize the FMU state")
        return self._call(self._fmu.serializeFMUState,
                          self._fn("SerializeFMUState" if self._v3 else "SerializeFMUstate"),
                          state)

    def deserialize_state(self, data: bytes):
        """A new state handle from bytes of :meth:`serialize_state`."""
        self._need("can_serialize_state", "deserialize the FMU state")
        return self._call(self._fmu.deserializeFMUState,
                          self._fn("DeserializeFMUState" if self._v3 else "DeSerializeFMUstate"),
                          data)

    @property
    def _v3(self) -> bool:
        return self.info.fmi_version == 3

    def _need(self, flag: str, what: str) -> None:
        if not getattr(self.info, flag):
            raise FMIError(self.name, what, 3, f"the FMU does not declare {flag} "
                           "(canGetAndSetFMUstate / canSerializeFMUstate)")
