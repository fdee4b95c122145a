"""Rotor and rotor-system config: file and inline blades, placement keys, and each mistake
reported at its key with the file named (messages asserted as users read them, through
``problems_from_validation_error`` as ``vortexhub check`` prints them)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.errors import problems_from_validation_error
from vortexhub.core.config.rotor import PolarCorrections, RotorConfig, RotorSystemConfig

DATA = Path(__file__).parent.parent / "data" / "rotors"
POLAR = str(DATA / "dji9443" / "dji9443-sec4-Re41039-smooth00.csv")
PLACE = {"sense": "CCW", "axis_B": [-1, 0, 0], "system": "main"}


def problems(model, data, context=None) -> list[str]:
    with pytest.raises(ValidationError) as exc:
        model.model_validate(data, context=context)
    return [str(p) for p in problems_from_validation_error(exc.value, "s.yaml", ("rotors", "r"),
                                                           model=model, data=data)]


def test_file_rotor_and_geometry():
    cfg = RotorConfig.model_validate({"file": "dji9443/DJI9443.csv", **PLACE},
                                     context={"base_dir": DATA})
    assert Path(cfg.file).is_absolute() and cfg.sense_sign == -1
    assert cfg.n_elements == 50 and cfg.spacing == "uniform" and not cfg.shed_hub
    assert cfg.corrections == PolarCorrections(rotational="none", extrapolation="viterna",
                                               compressibility="prandtl_glauert",
                                               hub_tip_loss="none")
    g = cfg.geometry("front")
    assert g.name == "front" and g.n_blades == 2 and g.r_tip == 0.12
    assert len(g.polars) == 50 and g.spline_k == 5 and g.spline_s == 1e-8


def test_overrides_and_one_polar_for_the_blade():
    cfg = RotorConfig.model_validate({
        "file": str(DATA / "apc10x7" / "apc10x7.csv"), **PLACE, "n_elements": 20,
        "spacing": "linear", "spacing_ratio": 0.2, "collective_deg": 2.0,
        "spline": {"k": 3, "s": 0.0}, "airfoil": {"polar": POLAR}})
    g = cfg.geometry("prop")
    assert g.spline_k == 3 and g.spline_s == 0.0 and g.collective_deg == 2.0
    assert np.diff(g.r_nodes)[-1] / np.diff(g.r_nodes)[0] == pytest.approx(0.2)
    assert {p.name for p in g.polars} == {"dji9443-sec4-Re41039-smooth00"}


def test_inline_rotor():
    cfg = RotorConfig.model_validate({
        "r_tip": 0.5, "r_hub": 0.05, "n_blades": 3, "chord": [[0, 0.1], [1, 0.05]],
        "twist_deg": [[0, 20], [1, 10]], "airfoils": [[0, POLAR], [1, POLAR]],
        "sense": "CW", "axis_B": [0, 0, -1], "system": "lift-1", "position_B": [1, 2, 0],
        "index_deg": 90})
    g = cfg.geometry("lift")
    assert g.n_blades == 3 and g.sweep_nodes == pytest.approx(np.zeros(51))
    # the hub at r/R = 0.1 on the linear 20 -> 10 deg twist
    assert g.twist_nodes_deg[0] == pytest.approx(19.0) and len(g.polars) == 50


def test_nan_and_negative_rpm_refused():
    assert RotorSystemConfig.model_validate({"rpm": 5400}).rpm.value(0.3) == 5400.0
    assert RotorSystemConfig().rpm is None
    assert problems(RotorSystemConfig, {"rpm": float("nan")}) == [
        "s.yaml: rotors.r.rpm: expected a finite number (got nan)"]
    assert problems(RotorSystemConfig, {"rpm": -100}) == [
        "s.yaml: rotors.r.rpm: rpm must be >= 0 [rev/min] (the sense is the rotor's), got a "
        "minimum of -100"]
    assert problems(RotorSystemConfig, {"rpm": {"type": "table", "t": [0, 1],
                                                "values": [0, -5]}})[0].endswith(
        "got a minimum of -5")


def test_a_collective_beyond_90_deg_refused():
    """The engine refuses |collective| >= 90 deg at run time; a constant, table, ramp, step or
    sine collective that reaches it is refused at load (check OK means the run starts)."""
    assert RotorSystemConfig.model_validate({"collective": "5deg"}).collective.value(0.0) == \
        pytest.approx(np.radians(5.0))
    assert problems(RotorSystemConfig, {"collective": "100deg"})[0].endswith(
        "collective must stay within +-90 deg (+-1.5708 rad), got 1.74533 .. 1.74533 rad")
    assert problems(RotorSystemConfig, {"collective": {"type": "sine", "amplitude": 1.0,
                                                       "frequency": 1.0, "offset": 0.8}})[0] \
        .endswith("got -0.2 .. 1.8 rad")


def test_nan_in_a_rotor_value_refused():
    assert problems(RotorConfig, {"file": str(DATA / "dji9443" / "DJI9443.csv"), **PLACE,
                                  "collective_deg": float("nan")}) == [
        "s.yaml: rotors.r.collective_deg: expected a finite number (got nan)"]


def test_unknown_key():
    assert problems(RotorConfig, {"file": str(DATA / "dji9443" / "DJI9443.csv"), **PLACE,
                                  "n_element": 30}) == [
        "s.yaml: rotors.r.n_element: unknown key (did you mean 'n_elements'?)"]


def test_required_placement_keys():
    out = problems(RotorConfig, {"file": str(DATA / "dji9443" / "DJI9443.csv")})
    assert out == ["s.yaml: rotors.r.sense: required key is missing",
                   "s.yaml: rotors.r.axis_B: required key is missing",
                   "s.yaml: rotors.r.system: required key is missing"]
    out = problems(RotorConfig, {"file": str(DATA / "dji9443" / "DJI9443.csv"), **PLACE,
                                 "axis_B": [0, 0, 0], "system": "a/b"})
    assert out == [
        "s.yaml: rotors.r.axis_B: axis_B must not be the zero vector (it is the thrust "
        "direction)",
        "s.yaml: rotors.r.system: rotor system name 'a/b': letters, digits, '_' and '-' only "
        "(it becomes the signal vehicle/rpm/<system>)"]


def test_missing_rotor_file():
    out = problems(RotorConfig, {"file": "nope/rotor.csv", **PLACE}, {"base_dir": DATA})
    assert len(out) == 1 and out[0].startswith(
        "s.yaml: rotors.r.file: file 'nope/rotor.csv' not found (looked in: ")


def test_broken_table_in_a_rotor_file_names_file_line_and_key(tmp_path):
    dst = tmp_path / "dji"
    shutil.copytree(DATA / "dji9443", dst)
    chord = dst / "DJI9443_chorddist.csv"
    chord.write_text(chord.read_text().replace("0.17,0.239225", "0.17,-0.239225"))
    out = problems(RotorConfig, {"file": "dji/DJI9443.csv", **PLACE}, {"base_dir": tmp_path})
    assert out == [f"s.yaml: rotors.r.file: {chord} line 5: c/R = -0.239225 must be > 0"]


def test_inline_mistakes_at_their_keys():
    base = {"r_tip": 0.5, "r_hub": 0.05, "n_blades": 2, "chord": [[0, 0.1], [1, 0.05]],
            "twist_deg": [[0, 20], [1, 10]], "airfoil": {"polar": POLAR}, **PLACE}
    assert problems(RotorConfig, {**base, "chord": [[0, 0.1], [0.5, -0.02], [1, 0.05]]}) == [
        "s.yaml: rotors.r.chord: row 1: c/R = -0.02 must be > 0"]
    assert problems(RotorConfig, {**base, "twist_deg": [[0.5, 20], [0.2, 10]]}) == [
        "s.yaml: rotors.r.twist_deg: row 1: r/R = 0.2 does not increase (the row before has "
        "0.5); rows must run hub to tip"]
    assert problems(RotorConfig, {**base, "r_hub": 0.6}) == [
        "s.yaml: rotors.r: r_hub (0.6 m) must be smaller than r_tip (0.5 m)"]
    assert problems(RotorConfig, {**base, "file": str(DATA / "dji9443" / "DJI9443.csv")}) == [
        "s.yaml: rotors.r: 'file' and the inline blade keys exclude each other: remove "
        "'r_tip', 'r_hub', 'n_blades', 'chord', 'twist_deg' (or 'file')"]
    no_polar = {k: v for k, v in base.items() if k != "airfoil"}
    assert problems(RotorConfig, no_polar) == [
        "s.yaml: rotors.r: no polar: the inline blade has no 'airfoils' table; give "
        "'airfoil' (one polar for the whole blade) or 'airfoils'"]
    assert problems(RotorConfig, {**base, "airfoils": [[0, "missing.csv"]]})[0].startswith(
        "s.yaml: rotors.r.airfoils: row 0: polar 'missing.csv': file 'missing.csv' not found")
    assert problems(RotorConfig, {**base, "n_elements": 3}) == [
        "s.yaml: rotors.r.n_elements: must be >= 4 (got 3)"]


def test_rotor_file_without_airfoil_table_needs_one_polar(tmp_path):
    dst = tmp_path / "dji"
    shutil.copytree(DATA / "dji9443", dst)
    blade = dst / "DJI9443_blade.csv"
    blade.write_text(blade.read_text().replace(
        "airfoil_files,DJI9443_airfoils.csv, Airfoil distribution\n", ""))
    rotor = str(dst / "DJI9443.csv")
    assert problems(RotorConfig, {"file": rotor, **PLACE}) == [
        f"s.yaml: rotors.r: no polar: rotor file {rotor} has no airfoil table (airfoil_files); "
        "give 'airfoil' (one polar for the whole blade)"]
    g = RotorConfig.model_validate({"file": rotor, **PLACE, "airfoil": {"polar": POLAR}}
                                   ).geometry("r")
    assert len(g.polars) == 50
