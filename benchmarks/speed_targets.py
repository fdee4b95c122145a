"""Issue 20's speed targets in one run: every benchmark behind them, then one table of figures.

Runs in turn, each as its own process with its output passed through:

1. ``engine_step.py --baseline`` (the swept wing's RK3 engine step per 1000 particles at 10k,
   20k, 40k, beside the numerics the issue started from; the lattice solve's share),
2. ``vpm_fast.py`` at 1M wake particles, accuracy 1e-3 (best of 3; no reference, no crossover),
3. ``vpm_direct.py`` at 20k (the float64 kernel against the FP64 peak measured in the run),
4. ``dust_weber.py`` (one engine step against DUST's at 10k and 20k particles), when DUST's
   binaries are given (``--dust-bin DIR`` or ``$DUST_BIN``; the recipe is in that script),

and prints, per target of the issue, the goal, the figure reached (read from the outputs
above) and whether it is met. The machine's CPU model and load are printed by each benchmark.

Run::

    python benchmarks/speed_targets.py --dust-bin /tmp/dust/build/bin     # ~25 min on 2 cores
    python benchmarks/speed_targets.py --skip dust --skip direct           # the others only
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
STAGES = ("engine", "fast", "direct", "dust")


def run(script: str, args: list[str]) -> str:
    """Run ``benchmarks/<script>`` with ``args``, echo its output as it comes, return it."""
    cmd = [sys.executable, "-u", str(HERE / script), *args]
    print(f"\n$ {' '.join(cmd[1:])}", flush=True)
    out = []
    with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          cwd=HERE.parent) as proc:
        for line in proc.stdout:
            print(line, end="", flush=True)
            out.append(line)
        rc = proc.wait()
    if rc != 0:
        print(f"({script} exited with {rc})", flush=True)
    return "".join(out)


def engine_figures(text: str) -> dict:
    """CPU s per 1k particles per RK3 step and the lattice's CPU share, per row name."""
    rows = re.findall(r"^\s*(now|baseline)\s+(\d+)\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+([\d.]+)\s+"
                      r"([\d.]+)", text, re.M)
    got: dict = {"now": [], "baseline": []}
    for name, n, lattice_cpu, per_1k in rows:
        got[name].append((int(n), float(per_1k), float(lattice_cpu)))
    return got


def fast_figures(text: str) -> dict:
    """Wall seconds of the 1M evaluation, its CPU seconds and errors."""
    m = re.search(r"^\s*1000000\s+\S+\s+.*?\s([\d.]+)\s+[\d.]+\s+nan\s+nan\s+([\d.e+-]+)\s+"
                  r"([\d.e+-]+)", text, re.M)
    c = re.search(r"CPU time fast ([\d.]+) s", text)
    if not m:
        return {}
    return {"wall": float(m.group(1)), "err_u": float(m.group(2)),
            "err_du": float(m.group(3)), "cpu": float(c.group(1)) if c else float("nan")}


def direct_figures(text: str) -> dict:
    """Percentage of the measured FP64 peak of the float64 u+∇u kernel, its pair rate."""
    m = re.search(r"u\+∇u\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+([\d.]+)\s+([\d.]+)\s+(\d+) % of the "
                  r"FP64 peak", text)
    peak = re.search(r"x\d+ cores = ([\d.]+)", text)
    if not m:
        return {}
    return {"gpairs": float(m.group(1)), "gflops": float(m.group(2)),
            "percent": float(m.group(3)), "peak": float(peak.group(1)) if peak else float("nan")}


def dust_figures(text: str) -> dict:
    """DUST / vortexhub wall and CPU ratios per row (euler, rk3)."""
    got: dict = {}
    for name, n, wall, cpu in re.findall(r"^vortexhub (euler|rk3)\s+(\d+)\s+[\d.]+\s+[\d.]+\s+"
                                         r"([\d.]+)\s+([\d.]+)", text, re.M):
        got.setdefault(name, []).append((int(n), float(wall), float(cpu)))
    return got


def summary(figs: dict) -> list[tuple[str, str, str, str]]:
    """Rows (target, goal, reached, status) from the parsed figures."""
    rows = []
    eng = figs.get("engine", {})
    if eng.get("now"):
        per_1k = [r[1] for r in eng["now"]]
        reached = " / ".join(f"{v:.4f}" for v in per_1k) + " at " + " / ".join(
            f"{r[0] / 1000:.0f}k" for r in eng["now"])
        if eng.get("baseline"):
            reached += " (baseline " + " / ".join(f"{r[1]:.4f}" for r in eng["baseline"]) + ")"
        rows.append(("engine step, CPU s per 1000 particles per RK3 step", "<= 0.05", reached,
                     "met" if max(per_1k) <= 0.05 else "missed"))
        lat = [r[2] for r in eng["now"]]
        rows.append(("lattice solve, share of the step's CPU", "<= 5 %",
                     " / ".join(f"{v:.1f} %" for v in lat), "met" if max(lat) <= 5 else "missed"))
    fast = figs.get("fast", {})
    if fast:
        rows.append(("FMM 1M u+∇u at accuracy 1e-3, wall", "<= 5 s",
                     f"{fast['wall']:.2f} s ({fast['cpu']:.1f} CPU s; errors u {fast['err_u']:.1e},"
                     f" ∇u {fast['err_du']:.1e})", "met" if fast["wall"] <= 5 else "missed"))
    direct = figs.get("direct", {})
    if direct:
        rows.append(("direct float64 u+∇u kernel, share of the measured FP64 peak", ">= 60 %",
                     f"{direct['percent']:.0f} % ({direct['gflops']:.1f} of {direct['peak']:.1f}"
                     f" GFLOP/s, {direct['gpairs']:.3f} Gpair/s)",
                     "met" if direct["percent"] >= 60 else "missed"))
    for name, vals in figs.get("dust", {}).items():
        walls = [v[1] for v in vals]
        rows.append((f"DUST / vortexhub per step, {name} (wall)", ">= 5x",
                     " / ".join(f"{w:.2f}x at {n / 1000:.0f}k" for n, w, _ in vals),
                     "met" if min(walls) >= 5 else "missed"))
    return rows


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dust-bin", default=os.environ.get("DUST_BIN"),
                    help="folder of dust_pre, dust, dust_post (the DUST stage is skipped "
                         "without it)")
    ap.add_argument("--skip", action="append", default=[], choices=STAGES)
    a = ap.parse_args(argv)
    t0 = time.perf_counter()
    figs = {}
    if "engine" not in a.skip:
        figs["engine"] = engine_figures(run("engine_step.py", ["--baseline"]))
    if "fast" not in a.skip:
        figs["fast"] = fast_figures(run("vpm_fast.py", [
            "--sizes", "1000000", "--accuracy", "1e-3", "--no-reference", "--no-crossover",
            "--repeat", "3"]))
    if "direct" not in a.skip:
        figs["direct"] = direct_figures(run("vpm_direct.py", ["--n", "20000"]))
    if "dust" not in a.skip and a.dust_bin:
        figs["dust"] = dust_figures(run("dust_weber.py", ["--dust-bin", a.dust_bin]))
    elif "dust" not in a.skip:
        print("\n(DUST stage skipped: no --dust-bin / $DUST_BIN)")
    print(f"\nissue 20 targets ({time.perf_counter() - t0:.0f} s wall for all of the above)")
    rows = summary(figs)
    widths = [max(len(r[k]) for r in rows + [("target", "goal", "reached", "status")])
              for k in range(4)]
    for r in [("target", "goal", "reached", "status"), *rows]:
        print("  ".join(v.ljust(w) for v, w in zip(r, widths, strict=True)).rstrip())


if __name__ == "__main__":
    main()
