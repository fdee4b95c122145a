"""What a run reports: the outcome of every plugin and of the run (``Bus.run`` returns it)."""

from __future__ import annotations

from dataclasses import dataclass, field

from vortexhub.core.bus.status import PluginError, Status

__all__ = ["PluginReport", "RunReport"]


@dataclass
class PluginReport:
    """Outcome of one plugin."""

    name: str
    role: str
    status: Status = Status.OK
    message: str = ""
    error: PluginError | None = None

    def to_dict(self) -> dict:
        """JSON-friendly form."""
        return {"role": self.role, "status": self.status.name, "message": self.message}


@dataclass
class RunReport:
    """Outcome of a run."""

    status: Status
    steps: int
    t_end_ns: int
    wall_s: float
    reason: str
    plugins: dict[str, PluginReport]
    errors: list[PluginError] = field(default_factory=list)
    trace: list[tuple[str, str, int]] = field(default_factory=list)

    @property
    def t_end_s(self) -> float:
        """Simulation time reached [s]."""
        return self.t_end_ns / 1e9

    def to_dict(self) -> dict:
        """JSON-friendly form."""
        return {"status": self.status.name, "steps": self.steps, "t_end_s": self.t_end_s,
                "wall_s": self.wall_s, "reason": self.reason,
                "plugins": {n: r.to_dict() for n, r in self.plugins.items()},
                "errors": [str(e) for e in self.errors]}
