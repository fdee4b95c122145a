"""Helpers of the tests that start processes and servers: a free loopback port, and stopping a
process by its PID (SIGTERM, then SIGKILL) with bounded waits.

Importable from every test module: ``tests/`` is on ``sys.path`` through ``tests/conftest.py``
(pytest's rootdir-conftest insertion)."""

from __future__ import annotations

import os
import signal
import socket
import subprocess

__all__ = ["free_port", "stop"]


def free_port() -> int:
    """A TCP port that is free on 127.0.0.1 now."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def stop(proc: subprocess.Popen, wait_s: float = 10.0) -> None:
    """Stop ``proc`` by its PID: SIGTERM and up to ``wait_s`` [s] to exit, then SIGKILL and
    up to 10 s; the process is reaped either way."""
    if proc.poll() is None:
        os.kill(proc.pid, signal.SIGTERM)
    try:
        proc.wait(wait_s)
    except subprocess.TimeoutExpired:
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(10)
