"""Cost of one step of DUST against one vortexhub engine step on the Weber wing (issue 20).

Issue 20 asks for an engine step at least 5x cheaper than DUST's on the Weber & Brebner wing at
matched particle count. This script runs both on the same case, on the same machine, in turns:

* DUST (Politecnico di Milano's open-source mid-fidelity solver, Fortran + OpenMP, its own
  fast multipole method) on the Weber & Brebner wing as ``configs/swept_wing.yaml`` has it:
  span 2.489 m, chord 0.4978 m, taper 1, 45 deg leading-edge sweep, no twist or dihedral,
  alpha 4.2 deg (the free stream tilted by 4.2 deg: 49.7 m/s), rho 0.93 kg/m^3, dt 2.5 ms
  (V dt = 0.124 m, a quarter chord). One ``v`` (vortex-lattice) parametric component of
  4 uniform chordwise x 100 uniform spanwise panels (two 50-panel regions, swept -45 and +45 deg
  from the left tip through the root to the right tip, as vortexhub's 100 x 4), symmetric
  section (NACA 0012: a flat mean line), no airfoil-table correction. VPM wake: DUST's
  defaults (one wake-panel row, then one particle per trailing-edge panel per step, i.e.
  100 particles per step; core radius from the panel's area, ``k_vortex_rad`` 1; vortex
  stretching, diffusion and divergence filtering on; explicit Euler steps) with the FMM on:
  octree boxes of ``box_length`` 4 m over the whole wake, 5 levels (0.125 m leaves),
  ``min_octree_part`` 5, ``multipole_degree`` 2 (the values of DUST's own examples; override
  with ``--dust-set``). DUST's per-step wall time is the difference of the "Elapsed wall time"
  it prints at the start of every step, its CPU time the difference of the process's
  utime + stime (all threads, /proc/PID/stat) read when that line arrives, and its particle
  count the "Number of particles" it prints in the step (``debug_level`` 5).
* vortexhub's engine step, timed as ``benchmarks/engine_step.py`` does (its ``build``:
  ``SurfaceCoupling.solve`` then ``advance``), with the packaged swept wing's numerics and
  ``engine.wake.max_length=null`` (the wake grows without bound, ~201 particles per step):
  the shipped Euler integrator and RK3 (``engine.vpm.integrator=rk3``) as two rows.

Interleaving: DUST runs until its field holds a target count and ``--samples`` steps at or
above it are timed; then it is stopped (SIGSTOP), each vortexhub field is grown to the same
count and ``--samples`` of its steps are timed, and DUST is resumed (SIGCONT; the DUST step
that the pause cut through is not used). So the machine's load hits both within seconds of
each other; every row prints /proc/loadavg. ``--repeats`` runs the whole sequence again. At
the end DUST writes one result and ``dust_post`` gives its integral loads: CL and CD in wind
axes (reference area 1.2390 m^2).

Printed per target and code: particles, wall and CPU seconds per step (mean of the samples),
the ratio DUST / vortexhub (wall and CPU), and the load average; first the CPU model.

Building DUST (Debian 12; 2 cores take ~1.5 min)::

    apt-get install gfortran cmake make liblapack-dev libblas-dev libopenblas-dev \\
        libcgns-dev libhdf5-dev
    # DUST's public sources (Politecnico di Milano's repository, or a fork of it such as
    # kuwt/dust 7419ea3 of 2023-11-29, the one measured here) in /tmp/dust/src
    mkdir -p /tmp/dust/build && cd /tmp/dust/build
    cmake -DCMAKE_BUILD_TYPE=Release -DWITH_PRECICE=NO \\
        -DCGNS_INC=/usr/include -DCGNS_LIB=/usr/lib/x86_64-linux-gnu ../src
    make -j2            # -> /tmp/dust/build/bin/{dust_pre,dust,dust_post}

(``CGNS_INC``/``CGNS_LIB`` are needed: DUST's CMakeLists.txt hard-codes a CGNS path of its
developers'. Release builds with -O3 -fopenmp.) DUST is not part of vortexhub: keep it out of
the repository.

Run::

    python benchmarks/dust_weber.py --dust-bin /tmp/dust/build/bin      # 10k and 20k
    DUST_BIN=/tmp/dust/build/bin python benchmarks/dust_weber.py --targets 10000 --samples 5
    python benchmarks/dust_weber.py --dust-only --dust-set n_octree_levels=6   # FMM tuning

A 20k-particle DUST run takes ~210 steps (4.5-10 min on 2 cores, depending on the load), a
vortexhub field ~100 steps per integrator. ``--keep DIR`` keeps DUST's inputs, log and results
there. DUST's two OpenMP threads suffer more than vortexhub from other processes on the cores
(its step has many parallel regions; under a load of 4 its trivial phases take ~8 ms each), so
compare rows of the same run only. ``--dust-threads 1`` runs DUST on one thread.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from engine_step import Run, load, machine

# the case (configs/swept_wing.yaml, configs/vehicles/weber_wing.yaml)
SPAN, CHORD, SWEEP_DEG, ALPHA_DEG = 2.489, 0.4978, 45.0, 4.2
V, RHO, DT, AREA = 49.7, 0.93, 0.0025, 1.2390
N_SPAN, N_CHORD = 100, 4
DUST_PER_STEP = N_SPAN  # one particle per trailing-edge panel per step (DUST's default)

VORTEXHUB_ROWS = {"vortexhub euler": [], "vortexhub rk3": ["engine.vpm.integrator=rk3"]}

WING_IN = """\
mesh_file_type = parametric
el_type = v
airfoil_table_correction = F
starting_point = (/{x_tip:.6f}, {y_tip:.6f}, 0.0/)
reference_chord_fraction = 0.0
nelem_chord = {n_chord}
type_chord = uniform
chord = {chord}
twist = 0.0
airfoil = NACA0012
span = {half}
sweep = -{sweep}
dihed = 0.0
nelem_span = {n_half}
type_span = uniform
chord = {chord}
twist = 0.0
airfoil = NACA0012
span = {half}
sweep = {sweep}
dihed = 0.0
nelem_span = {n_half}
type_span = uniform
chord = {chord}
twist = 0.0
airfoil = NACA0012
"""

DUST_PRE_IN = """\
comp_name = wing
geo_file = wing.in
ref_tag = 0
file_name = geo_input.h5
"""

DUST_POST_IN = """\
basename = Post/post
data_basename = Output/weber
analysis = {
  type = integral_loads
  name = loads
  start_res = 1
  end_res = 1
  step_res = 1
  format = dat
  component = wing
  reference_tag = 0
}
"""


def dust_settings(steps: int, overrides: list[str]) -> dict[str, str]:
    """dust.in's entries for ``steps`` steps; ``overrides`` are KEY=VALUE strings."""
    ua = math.radians(ALPHA_DEG)
    wake = steps * V * DT + 4.0  # [m] the wake's length, and a margin
    box = 4.0
    nx = math.ceil((wake + 2.0) / box)
    s = {
        "basename": "./Output/weber",
        "debug_level": "5",  # 5: prints the particle count of every step
        "tstart": "0.0",
        "tend": f"{steps * DT:.6f}",
        "dt": f"{DT}",
        "dt_out": f"{steps * DT:.6f}",  # one result, at the end (for the loads)
        "output_start": "F",
        "geometry_file": "geo_input.h5",
        "u_inf": f"(/{V * math.cos(ua):.6f}, 0.0, {V * math.sin(ua):.6f}/)",
        "rho_inf": f"{RHO}",
        "n_wake_panels": "1",
        "n_wake_particles": f"{steps * DUST_PER_STEP + 10_000}",
        "particles_box_min": "(/-2.0, -4.0, -4.0/)",
        "particles_box_max": f"(/{nx * box - 2.0:.1f}, 4.0, 4.0/)",
        "fmm": "T",
        "box_length": f"{box}",
        "n_box": f"(/{nx}, 2, 2/)",
        "octree_origin": "(/-2.0, -4.0, -4.0/)",
        "n_octree_levels": "5",
        "min_octree_part": "5",
        "multipole_degree": "2",
    }
    for kv in overrides:
        k, _, v = kv.partition("=")
        s[k.strip()] = v.strip()
    return s


def write_case(work: Path, steps: int, overrides: list[str]) -> dict[str, str]:
    """DUST's inputs for the Weber wing in ``work``; returns dust.in's entries."""
    half = SPAN / 2
    x_tip = half * math.tan(math.radians(SWEEP_DEG))
    (work / "wing.in").write_text(WING_IN.format(
        x_tip=x_tip, y_tip=-half, n_chord=N_CHORD, chord=CHORD, half=half, sweep=SWEEP_DEG,
        n_half=N_SPAN // 2))
    (work / "dust_pre.in").write_text(DUST_PRE_IN)
    (work / "dust_post.in").write_text(DUST_POST_IN)
    s = dust_settings(steps, overrides)
    (work / "dust.in").write_text("".join(f"{k} = {v}\n" for k, v in s.items()))
    for d in ("Output", "Post"):
        (work / d).mkdir(exist_ok=True)
    return s


def find_dust(bin_dir: str | None) -> dict[str, str]:
    """Paths of dust_pre, dust and dust_post in ``bin_dir``; exits if any is missing."""
    if not bin_dir:
        sys.exit("dust_weber: no DUST binaries: pass --dust-bin DIR or set DUST_BIN (the folder "
                 "with dust_pre, dust, dust_post; see this script's docstring to build them)")
    exes = {n: os.path.join(bin_dir, n) for n in ("dust_pre", "dust", "dust_post")}
    missing = [p for p in exes.values() if not (os.path.isfile(p) and os.access(p, os.X_OK))]
    if missing:
        sys.exit(f"dust_weber: DUST binaries not found: {', '.join(missing)} (see this "
                 "script's docstring to build them)")
    return exes


def proc_cpu(pid: int) -> float:
    """CPU seconds (utime + stime, all threads) of process ``pid``."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


@dataclass
class Step:
    """One DUST step: its number, particles, and wall and CPU seconds."""
    it: int
    n: int
    wall: float
    cpu: float


@dataclass
class DustRun:
    """A running DUST whose steps are read from its stdout as they end."""
    exes: dict[str, str]
    work: Path
    proc: subprocess.Popen | None = None
    log: list[str] = field(default_factory=list)
    pauses: int = 0
    threads: int | None = None

    def start(self) -> None:
        pre = subprocess.run([self.exes["dust_pre"]], cwd=self.work, capture_output=True,
                             text=True, check=False)
        if pre.returncode or not (self.work / "geo_input.h5").exists():
            sys.exit(f"dust_weber: dust_pre failed ({pre.returncode}):\n{pre.stdout[-2000:]}"
                     f"{pre.stderr[-2000:]}")
        env = dict(os.environ, GFORTRAN_UNBUFFERED_ALL="1")  # lines arrive as printed
        if self.threads:
            env["OMP_NUM_THREADS"] = str(self.threads)
        self.proc = subprocess.Popen([self.exes["dust"]], cwd=self.work, env=env, text=True,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     bufsize=1)

    def steps(self):
        """Yield each finished step not cut through by a pause."""
        it = n = None
        start = None  # (wall, cpu, pauses) at the start of step ``it``
        for line in self.proc.stdout:
            self.log.append(line)
            if m := re.match(r"\s*--> Step\s+(\d+)", line):
                new_it = int(m.group(1))
            elif m := re.match(r"\s*Elapsed wall time:\s*([-\d.Ee+]+)", line):
                now = (float(m.group(1)), proc_cpu(self.proc.pid), self.pauses)
                if start is not None and n is not None and now[2] == start[2]:
                    yield Step(it, n, now[0] - start[0], now[1] - start[1])
                it, n, start = new_it, None, now
            elif m := re.match(r"\s*Number of particles:\s*(\d+)", line):
                n = int(m.group(1))

    def pause(self) -> None:
        self.pauses += 1
        self.proc.send_signal(signal.SIGSTOP)

    def resume(self) -> None:
        self.proc.send_signal(signal.SIGCONT)

    def finish(self, timeout: float) -> int:
        """Read DUST's output to its end; its exit status."""
        for line in self.proc.stdout:
            self.log.append(line)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return self.proc.wait()


def dust_loads(exes: dict[str, str], work: Path) -> tuple[float, float] | None:
    """CL and CD (wind axes) of DUST's last result, from dust_post's integral loads."""
    subprocess.run([exes["dust_post"]], cwd=work, capture_output=True, check=False)
    f = work / "Post" / "post_loads.dat"
    if not f.exists():
        return None
    rows = [r for r in f.read_text().splitlines() if r.strip() and not r.lstrip().startswith("#")]
    if not rows:
        return None
    _, fx, _, fz = (float(v) for v in rows[-1].split()[:4])
    a, qs = math.radians(ALPHA_DEG), 0.5 * RHO * V**2 * AREA
    return ((fz * math.cos(a) - fx * math.sin(a)) / qs, (fx * math.cos(a) + fz * math.sin(a)) / qs)


def vortexhub_run(sets: list[str]) -> Run:
    """A vortexhub swept wing whose wake grows without bound (engine_step.py's ``Run``), its
    first (compiling) step taken."""
    run = Run(["engine.wake.max_length=null", *sets])
    run.step()
    return run


def timed(run: Run, target: int, samples: int) -> tuple[float, float, float]:
    """Grow ``run``'s wake to ``target`` particles; mean (particles, wall [s], CPU [s]) of
    ``samples`` steps."""
    while run.field.n < target:
        run.step()
    rows = np.array([run.step()[:3] for _ in range(samples)])
    return tuple(rows.mean(axis=0))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dust-bin", default=os.environ.get("DUST_BIN"),
                    help="folder with dust_pre, dust, dust_post (default: $DUST_BIN)")
    ap.add_argument("--targets", default="10000,20000", help="comma-separated particle counts")
    ap.add_argument("--samples", type=int, default=3, help="timed steps per target and code")
    ap.add_argument("--repeats", type=int, default=1, help="runs of the whole sequence")
    ap.add_argument("--dust-set", action="append", default=[], metavar="KEY=VALUE",
                    help="a dust.in entry (repeatable), e.g. n_octree_levels=6")
    ap.add_argument("--dust-threads", type=int, default=None,
                    help="DUST's OMP_NUM_THREADS (default: OpenMP's, all cores)")
    ap.add_argument("--dust-only", action="store_true", help="time DUST alone")
    ap.add_argument("--keep", default=None, metavar="DIR", help="run DUST in DIR and keep it")
    a = ap.parse_args(argv)
    exes = find_dust(a.dust_bin)
    targets = sorted(int(t) for t in a.targets.split(","))
    # DUST's count at step k is 100 (k - 1); the samples, the step the pause cuts, a margin
    steps = math.ceil(targets[-1] / DUST_PER_STEP) + 2 * a.samples + 3

    hubs = {} if a.dust_only else {k: vortexhub_run(s) for k, s in VORTEXHUB_ROWS.items()}
    try:
        print(machine())
    except ValueError:  # numba's threading layer starts with the first parallel kernel
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        m = re.search(r"Model name:\s*(.+)", out)
        print(f"CPU: {m.group(1).strip() if m else '?'}; {os.cpu_count()} logical cores")
    print(f"Weber wing, {N_SPAN} x {N_CHORD} vortex lattice, dt {DT} s, VPM wake; "
          f"load {load()}", flush=True)
    settings = dust_settings(steps, a.dust_set)
    keys = ("n_wake_panels", "k_vortex_rad", "box_length", "n_box", "n_octree_levels",
            "min_octree_part", "multipole_degree")
    print("DUST: " + ", ".join(f"{k} {settings.get(k, '(default)')}" for k in keys)
          + f"; OpenMP threads {a.dust_threads or os.environ.get('OMP_NUM_THREADS', 'all')}",
          flush=True)
    print(f"{'code':<16} {'particles':>9} {'wall/step':>10} {'cpu/step':>9} {'DUST/ wall':>10} "
          f"{'DUST/ cpu':>10}  load (1, 5, 15 min)")
    print(f"{'':<16} {'':>9} {'[s]':>10} {'[s]':>9} {'ratio':>10} {'ratio':>10}")
    table = []
    for rep in range(a.repeats):
        if rep:
            hubs = {} if a.dust_only else {k: vortexhub_run(s) for k, s in VORTEXHUB_ROWS.items()}
        work = Path(a.keep) / f"run{rep}" if a.keep else Path(tempfile.mkdtemp(prefix="dust_"))
        work.mkdir(parents=True, exist_ok=True)
        write_case(work, steps, a.dust_set)
        dust = DustRun(exes, work, threads=a.dust_threads)
        dust.start()
        gen = dust.steps()
        t_run = time.perf_counter()
        try:
            for target in targets:
                got = []
                for s in gen:
                    if s.n >= target:
                        got.append(s)
                    if len(got) == a.samples:
                        break
                if len(got) < a.samples:
                    print(f"DUST ended before {target} particles (see its log)")
                    break
                dust.pause()
                try:
                    n = np.mean([s.n for s in got])
                    dw, dc = np.mean([s.wall for s in got]), np.mean([s.cpu for s in got])
                    row = [("DUST", n, dw, dc, math.nan, math.nan, load())]
                    for name, hub in hubs.items():
                        hn, hw, hc = timed(hub, target, a.samples)
                        row.append((name, hn, hw, hc, dw / hw, dc / hc, load()))
                finally:
                    dust.resume()
                for r in row:
                    ratio = (" " * 21 if math.isnan(r[4]) else f"{r[4]:10.2f} {r[5]:10.2f}")
                    print(f"{r[0]:<16} {r[1]:9.0f} {r[2]:10.3f} {r[3]:9.3f} {ratio}  {r[6]}",
                          flush=True)
                table += row
            gen.close()
            rc = dust.finish(timeout=600)
        finally:
            if dust.proc.poll() is None:
                dust.resume()
                dust.proc.kill()
                dust.proc.wait()
        (work / "dust.log").write_text("".join(dust.log))
        per_step = sorted({s for s in re.findall(r"Number of particles:\s*(\d+)",
                                                 "".join(dust.log))}, key=int)
        dn = np.diff([int(v) for v in per_step])
        loads = dust_loads(exes, work) if rc == 0 else None
        print(f"DUST run {rep}: exit {rc}, {time.perf_counter() - t_run:.0f} s wall; "
              f"particles per step {np.median(dn) if dn.size else '?'}"
              + (f"; CL {loads[0]:.4f}, CD {loads[1]:.5f} at t = {steps * DT:g} s" if loads
                 else "; no loads"), flush=True)
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    print("ratio: DUST's wall (cpu) time per step over vortexhub's at the same target")


if __name__ == "__main__":
    main()
