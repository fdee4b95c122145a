"""``vortexhub replay``'s function: overview, CSV, PNG, VTK, time slices and bad requests.

Reference: the values the test source emitted; CSV numbers are written with repr and must
parse back to the same doubles; VTK files are read back as XML and their point count checked.
"""

import csv
import io
import re

import numpy as np
import pytest
from rich.console import Console

import vortexhub.replay as replay
from vortexhub.core.bus import Bus, Plugin, PluginSpec, Signal
from vortexhub.plugins.mcap.logger import McapLogger

DT_NS = 5_000_000


class Wing(Plugin):
    def spec(self):
        return PluginSpec(outputs=[
            Signal("aero/CL", "1"), Signal("aero/force_B", "N", (3,), frame="B"),
            Signal("aero/particles", "mixed", (-1, 7), frame="N", start=None),
            Signal("aero/lifting_lines_N", "m", (-1, 2, 3), frame="N", start=None)],
            feedthrough=False)

    def initialize(self, t_ns):
        self.k = 0

    def get_outputs(self):
        k = self.k
        parts = np.arange((k + 1) * 2 * 7, dtype=float).reshape(-1, 7) + k
        lines = np.array([[[0.0, -1.0, 0.0], [0.0, 0.0, 0.0]], [[0.0, 0.0, 0.0], [0, 1, 0]]])
        return {"aero/CL": 0.1 * k + 0.05, "aero/force_B": [k, 2.0 * k, -3.0 * k],
                "aero/particles": parts, "aero/lifting_lines_N": lines + k}

    def do_step(self, t_ns, dt_ns):
        self.k += 1


@pytest.fixture
def log(tmp_path):
    log = McapLogger("log", {"every": {"aero/particles": 2}})
    Bus([Wing("aero"), log], DT_NS, 20, run_dir=tmp_path).run(
        before_finalize=lambda r: log.on_summary({"figures": {"CL": 2.05}, "status": "OK"}))
    return tmp_path / "run.mcap"


def _console():
    return Console(file=io.StringIO(), width=160)


def test_overview_csv_plot_and_slices(log, tmp_path):
    con = _console()
    out = replay.export(log, csv=["aero/CL,aero/force_B"], plot=["aero/*"], start=0.02,
                        end=0.05, out=tmp_path / "x", console=con)
    text = con.file.getvalue()
    assert "status OK" in text and "/aero/particles" in text and "PointCloud" in text
    assert "CL" in text  # the summary figures
    (cl_csv, f_csv) = out["csv"]
    assert cl_csv.name == "aero_CL.csv" and f_csv.name == "aero_force_B.csv"
    rows = list(csv.reader(cl_csv.open()))
    assert rows[0] == ["t [s]", "aero/CL [1]"]
    ks = np.arange(4, 11)  # 0.02 s .. 0.05 s at 5 ms
    assert [float(r[0]) for r in rows[1:]] == list(ks * DT_NS / 1e9)
    assert [float(r[1]) for r in rows[1:]] == [0.1 * k + 0.05 for k in ks]
    rows = list(csv.reader(f_csv.open()))
    assert rows[0] == ["t [s]", "aero/force_B.x [N]", "aero/force_B.y [N]", "aero/force_B.z [N]"]
    assert [float(v) for v in rows[1][1:]] == [4.0, 8.0, -12.0]
    assert [p.name for p in out["plots"]] == ["aero_CL.png", "aero_force_B.png"]
    for p in out["plots"]:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_vtk_reexport_of_particles_and_lines(log, tmp_path):
    out = replay.export(log, vtk=[0.031], out=tmp_path / "v", console=_console())
    names = sorted(p.name for p in out["vtk"])
    assert names == ["lifting_lines_t0p031000.vtu", "particles_t0p031000.vtu"]
    rec = replay.open(log)
    t_cloud, rows = rec.particles(0.031)
    assert t_cloud == pytest.approx(0.03)  # clouds every 2 ticks: 0.030 s is the last one
    assert rows.shape == (7 * 2, 7) and rows[0, 0] == 6.0
    for p in out["vtk"]:  # the XML header before pyevtk's appended binary data
        head = p.read_bytes().split(b"<AppendedData")[0].decode()
        n = int(re.search(r'NumberOfPoints="(\d+)"', head).group(1))
        assert n == (14 if p.name.startswith("particles") else 4)


def test_bad_requests_are_reported_before_anything_is_written(log, tmp_path):
    with pytest.raises(replay.ReplayError, match="no recorded signal matches 'aero/CLL'"):
        replay.export(log, csv=["aero/CLL"], out=tmp_path / "y", console=_console())
    assert not (tmp_path / "y").exists()
    with pytest.raises(replay.ReplayError, match="variable shape"):
        replay.export(log, csv=["aero/particles"], console=_console())
    with pytest.raises(replay.ReplayError, match="before the first recorded geometry"):
        replay.export(log, vtk=[-1.0], console=_console())
    con = _console()
    assert replay.replay_command(log, csv=["nope/x"], console=con) == 2
    assert "no recorded signal matches 'nope/x'" in con.file.getvalue()
    assert replay.replay_command(log, csv=["aero/CL"], console=_console()) == 0
    bad = tmp_path / "bad.mcap"
    bad.write_text("not mcap")
    with pytest.raises(replay.ReplayError, match="not an MCAP file"):
        replay.open(bad)


def test_a_cut_log_is_read_and_flagged(log, tmp_path):
    data = log.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    con = _console()
    assert replay.replay_command(cut, console=con) == 0
    assert "truncated" in con.file.getvalue()
    assert not replay.open(cut).complete
