"""Study files and their cases (issue 19): parsing, the designs expanded against hand-built
lists, deterministic case ids, and every mistake reported with the file and the key.

References: grid = ``itertools.product`` order (the first parameter slowest), zip = the i-th
values together, both written out by hand here; lhs = ``scipy.stats.qmc.LatinHypercube`` with
the study's seed, scaled to the bounds (checked against a direct call and by the Latin property:
one point in each of the n strata of every parameter). Values are compared exactly (ranges are
rounded to 12 significant digits by design).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from vortexhub.core.config import ConfigError
from vortexhub.study import expand, load_study
from vortexhub.study.cases import case_id
from vortexhub.study.schema import find_study, packaged_studies


def write(tmp_path: Path, text: str, name: str = "s.yaml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def problems(path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_study(path)
    return [str(p) for p in info.value.problems]


def test_grid_is_the_product_in_order(tmp_path):
    study = load_study(write(tmp_path, """
        scenario: freefall
        set: [plugins.log.enabled=false]
        parameters:
          a: {key: run.t_end, values: [0.1, 0.2]}
          b: {key: "plugins.fdm.config.initial.altitude", values: [10, 20, 30]}
    """))
    cases = expand(study)
    assert [(c.params["a"], c.params["b"]) for c in cases] == [
        (0.1, 10), (0.1, 20), (0.1, 30), (0.2, 10), (0.2, 20), (0.2, 30)]
    assert [c.id for c in cases[:2]] == ["a-0.1_b-10", "a-0.1_b-20"]
    assert cases[0].overrides == ["plugins.log.enabled=false", "run.t_end=0.1",
                                  "plugins.fdm.config.initial.altitude=10"]
    assert study.folder_name == "s"
    assert len({c.key for c in cases}) == 6


def test_zip_and_range(tmp_path):
    study = load_study(write(tmp_path, """
        name: zipped
        scenario: freefall
        design: zip
        parameters:
          t: {key: run.t_end, range: {start: 0.1, stop: 0.3, step: 0.1}}
          h: {key: "plugins.fdm.config.initial.altitude", values: [100.0, 200.0, 300.0]}
        repeats: 2
        repeat_key: plugins.fdm.config.initial.altitude
    """))
    cases = expand(study)
    assert [(c.params["t"], c.params["h"], c.repeat) for c in cases] == [
        (0.1, 100.0, 0), (0.1, 100.0, 1), (0.2, 200.0, 0), (0.2, 200.0, 1),
        (0.3, 300.0, 0), (0.3, 300.0, 1)]
    assert [c.id for c in cases[:2]] == ["t-0.1_h-100", "t-0.1_h-100_r1"]
    assert cases[1].overrides[-1] == "plugins.fdm.config.initial.altitude=1"


def test_range_by_num_and_ids_stable():
    from vortexhub.study.schema import Range

    assert Range(start=0.1, stop=0.7, step=0.1).values() == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    assert Range(start=0.0, stop=1.0, num=5).values() == [0.0, 0.25, 0.5, 0.75, 1.0]
    assert case_id({"alpha_deg": 4.2}) == "alpha_deg-4.2"
    assert case_id({"euler": [0, 4.2, 0]}) == ""  # not a folder name: a hashed id instead


def test_lhs_with_a_seed(tmp_path):
    from scipy.stats import qmc

    text = """
        scenario: freefall
        design: lhs
        samples: 6
        seed: {seed}
        parameters:
          t: {{key: run.t_end, bounds: [0.1, 0.7]}}
          h: {{key: "plugins.fdm.config.initial.altitude", bounds: [100.0, 400.0]}}
    """
    cases = expand(load_study(write(tmp_path, text.format(seed=7))))
    got = np.array([[c.params["t"], c.params["h"]] for c in cases])
    want = qmc.scale(qmc.LatinHypercube(d=2, seed=7).random(6), [0.1, 100.0], [0.7, 400.0])
    np.testing.assert_array_equal(got, want)
    for j, (lo, hi) in enumerate([(0.1, 0.7), (100.0, 400.0)]):  # one point per stratum
        strata = np.floor((got[:, j] - lo) / (hi - lo) * 6).astype(int)
        assert sorted(strata) == list(range(6))
    again = expand(load_study(write(tmp_path, text.format(seed=7))))
    assert [c.id for c in again] == [c.id for c in cases]
    other = expand(load_study(write(tmp_path, text.format(seed=8))))
    assert [c.params for c in other] != [c.params for c in cases]


def test_mistakes_name_the_file_and_the_key(tmp_path):
    found = problems(write(tmp_path, """
        scenario: freefall
        parameters:
          a: {key: run.t_end, values: [0.1], rnage: 3}
        figurs: [x]
    """, "bad.yaml"))
    assert any(p.startswith("bad.yaml: figurs: unknown key (did you mean 'figures'?)")
               for p in found), found
    assert any(p.startswith("bad.yaml: parameters.a.rnage: unknown key") for p in found), found
    found = problems(write(tmp_path, """
        scenario: freefall
        design: lhs
        parameters:
          a: {key: run.t_end, bounds: [0.1, 0.2]}
    """, "lhs.yaml"))
    assert any("lhs.yaml" in p and "seed" in p for p in found), found
    found = problems(write(tmp_path, """
        scenario: freefall
        design: zip
        parameters:
          a: {key: run.t_end, values: [0.1, 0.2]}
          b: {key: run.dt, values: [0.001]}
    """, "zip.yaml"))
    assert any("zip.yaml" in p and "a: 2, b: 1" in p for p in found), found
    found = problems(write(tmp_path, """
        scenario: freefall
        parameters:
          a: {key: run.t_end, values: [0.1], range: {start: 0, stop: 1, num: 3}}
    """, "both.yaml"))
    assert any(p.startswith("both.yaml: parameters.a: give exactly one of values, range and "
                            "bounds") for p in found), found
    found = problems(write(tmp_path, """
        scenario: no_such_scenario
        parameters:
          a: {key: run.t_end, values: [0.1]}
        reference: {file: nope.csv, parameter: a, figures: {x: x}}
    """, "ref.yaml"))
    assert any(p.startswith("ref.yaml: scenario: no such file or packaged scenario") for p in
               found), found
    assert any(p.startswith("ref.yaml: reference.file: no such file") for p in found), found


def test_packaged_studies_are_found_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert {"weber_alpha", "apc10x7_J"} <= set(packaged_studies())
    assert find_study("studies/weber_alpha.yaml") == packaged_studies()["weber_alpha"]
    weber = load_study("studies/weber_alpha.yaml")
    assert [c.params["alpha_deg"] for c in expand(weber)] == [2.1, 4.2, 6.3, 8.4, 10.5]
    assert expand(weber)[1].overrides == ["engine.state.euler_deg[1]=4.2"]
    apc = load_study("apc10x7_J")
    assert [c.params["J"] for c in expand(apc)] == [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]
    with pytest.raises(ConfigError, match="no such file or packaged study"):
        find_study("studies/weber_alhpa.yaml")


def test_numba_threads_rule():
    """workers x threads per case <= cores, one case per worker (docs/studies.md)."""
    from vortexhub.study.execute import local_plan

    assert local_plan(5, cores=2) == (2, 1)
    assert local_plan(5, cores=16) == (5, 3)
    assert local_plan(1, cores=8) == (1, 8)
    assert local_plan(40, cores=16) == (16, 1)
    assert local_plan(40, cores=16, threads=4) == (4, 4)
    assert local_plan(40, cores=16, workers=2) == (2, 8)


def test_table_rows_reference_errors_pending_and_stale(tmp_path):
    """Rows in the study's order; <figure>_err = model / reference - 1 at the reference's x;
    an outcome recorded under another key (other overrides) is pending again."""
    from vortexhub.study.results import table_rows
    from vortexhub.study.sweep import _check_figures

    (tmp_path / "ref.csv").write_text("# measured\nx,CL\n1.0,0.5\n2.0,\n")
    study = load_study(write(tmp_path, """
        scenario: freefall
        parameters:
          x: {key: run.t_end, values: [1.0, 2.0, 3.0]}
        figures: [CL]
        reference: {file: ref.csv, parameter: x, figures: {CL: CL}}
    """))
    cases = expand(study)
    record = {cases[0].id: {"status": "ok", "figures": {"CL": 0.55}, "key": cases[0].key},
              cases[1].id: {"status": "ok", "figures": {"CL": 1.0}, "key": "other"}}
    from vortexhub.study.plots import reference_points

    rows = table_rows(study, cases, record, reference_points(study))
    assert [r["status"] for r in rows] == ["ok", "pending", "pending"]
    assert rows[0]["CL_ref"] == 0.5 and rows[0]["CL_err"] == pytest.approx(0.1, rel=1e-12)
    assert rows[1]["CL"] is None and rows[1]["CL_ref"] is None
    outcome = {"status": "ok", "figures": {"CD": 0.1}}
    _check_figures(study, outcome)
    assert outcome["status"] == "failed" and "figures ['CL'] are not in summary.json" in \
        outcome["error"]


def test_a_study_folder_is_run_by_one_sweep_at_a_time(tmp_path):
    """.sweep.lock holds the pid of the sweep running the folder; a live one refuses a second
    sweep (before anything runs), one of an ended process is taken over."""
    import os
    import subprocess
    import sys

    from vortexhub.study import sweep
    from vortexhub.study.sweep import LOCK, _lock

    study = write(tmp_path, """
        scenario: freefall
        parameters:
          t: {key: run.t_end, values: [0.01]}
    """)
    folder = tmp_path / "out"
    folder.mkdir()
    (folder / LOCK).write_text(f"{os.getppid()}\n")  # the process that started pytest: alive
    with pytest.raises(ConfigError, match=r"another sweep \(pid \d+\) is running"):
        sweep(study, out=folder)
    assert not (folder / "results.json").exists()
    ended = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                           capture_output=True, text=True, check=True, timeout=60)
    (folder / LOCK).write_text(ended.stdout)
    assert _lock(folder).read_text().strip() == str(os.getpid())
