"""Wing geometry, spacing, polars and the vehicle config (reference: closed-form planform data)."""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.vehicle import SurfaceConfig, VehicleConfig, build_vehicle
from vortexhub.core.geometry.airfoil import load_polar_csv, naca4_coordinates
from vortexhub.core.geometry.spacing import spacing_nodes
from vortexhub.core.geometry.wing import WingGeometry, mesh_wing

WEBER = "/work/shared/validation/weber_brebner_swept_wing"


def test_swept_wing_planform():
    g = WingGeometry("w", span=2.489, root_chord=0.4978, sweep_deg=45.0, n_span=10, n_chord=2)
    m = mesh_wing(g)
    assert m.nodes_B.shape == (11, 3, 3)
    # tips at y = -b/2 and b/2, ordered left to right, LE swept back by tan(45) * b/2
    assert m.nodes_B[0, 0, 1] == pytest.approx(-1.2445)
    assert m.nodes_B[-1, 0, 1] == pytest.approx(1.2445)
    assert m.nodes_B[-1, 0, 0] == pytest.approx(-1.2445, abs=1e-12)
    assert m.nodes_B[5, 0] == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)  # root LE at origin
    # streamwise chord everywhere (taper 1), area b c, MAC = c
    assert np.allclose(m.nodes_B[:, 0, 0] - m.nodes_B[:, -1, 0], 0.4978)
    assert m.area == pytest.approx(2.489 * 0.4978)
    assert m.mac == pytest.approx(0.4978)


def test_taper_quarter_chord_sweep_and_twist():
    g = WingGeometry("w", span=4.0, root_chord=1.0, taper=0.5, sweep_deg=30.0,
                     sweep_ref="quarter_chord", twist_tip_deg=-3.0, n_span=8)
    m = mesh_wing(g)
    tip, root = m.nodes_B[-1], m.nodes_B[4]
    qc_tip = tip[0] + 0.25 * (tip[1] - tip[0])
    qc_root = root[0] + 0.25 * (root[1] - root[0])
    assert (qc_root[0] - qc_tip[0]) / 2.0 == pytest.approx(np.tan(np.radians(30.0)))
    # tip chord 0.5 m twisted 3 deg nose down about its quarter chord
    d = tip[1] - tip[0]
    assert np.linalg.norm(d) == pytest.approx(0.5)
    assert np.degrees(np.arctan2(-d[2], -d[0])) == pytest.approx(3.0)
    assert m.area == pytest.approx(4.0 * 0.75)


def test_spacings():
    s = spacing_nodes("geometric", 10, 10.0)
    lengths = np.diff(s)
    assert lengths[0] / lengths[-1] == pytest.approx(10.0)
    assert s[0] == 0.0 and s[-1] == pytest.approx(1.0)
    c = spacing_nodes("cosine", 20)
    assert np.diff(c)[-1] < np.diff(c)[0]
    with pytest.raises(ValueError, match="unknown spacing"):
        spacing_nodes("chebyshev", 4)


def test_one_sided_fin_orientation():
    g = WingGeometry("fin", span=1.0, root_chord=0.5, symmetric=False, n_span=4,
                     orientation_deg=(-90.0, 0.0, 0.0))
    m = mesh_wing(g)
    # rolled -90 deg: the span runs along -z (up) in the body frame
    assert m.nodes_B[-1, 0] == pytest.approx([0.0, 0.0, -1.0], abs=1e-12)


def test_polar_files():
    p = load_polar_csv(f"{WEBER}/xf-rae101-il-1000000.csv", drag="pressure")
    assert p.cd_at(np.radians(2.0)) == pytest.approx(0.00107)  # Cdp column at 2 deg
    t = load_polar_csv(f"{WEBER}/xf-rae101-il-1000000.csv", drag="total")
    assert t.cd_at(np.radians(2.0)) == pytest.approx(0.00533)
    q = load_polar_csv(f"{WEBER}/rae101-Re1p7e6.csv")
    assert q.cl_at(np.radians(4.0)) == pytest.approx(0.4256193612451534)
    with pytest.raises(ValueError, match="no column 'cdp'"):
        load_polar_csv(f"{WEBER}/rae101-Re1p7e6.csv", drag="pressure")


def test_naca_contour():
    xy = naca4_coordinates("naca0012", 101)
    assert xy[:, 1].max() == pytest.approx(0.06, abs=2e-4)  # 12 % thick
    assert xy[0] == pytest.approx([1.0, 0.0], abs=1e-12)  # closed trailing edge (-0.1036)


def test_vehicle_config_errors():
    with pytest.raises(ValidationError, match="even n_span"):
        SurfaceConfig(span=1.0, chord=0.2, n_span=11)
    with pytest.raises(ValidationError, match="Extra inputs are not permitted"):
        SurfaceConfig(span=1.0, chord=0.2, sweep=3.0)
    with pytest.raises(ValidationError, match="unknown surface 'tail'"):
        VehicleConfig(surfaces={"wing": {"span": 1.0, "chord": 0.2}},
                      tilting={"elev": {"surfaces": ["tail"]}})
    with pytest.raises(ValidationError, match="not found"):
        SurfaceConfig(span=1.0, chord=0.2, airfoil={"polar": "no/such/polar.csv"})


def test_build_vehicle_reference_defaults():
    v = build_vehicle(VehicleConfig(surfaces={"wing": {"span": 2.0, "chord": 0.5, "taper": 0.6,
                                                        "n_span": 4}}))
    assert v.reference.area == pytest.approx(2.0 * 0.4)
    assert v.reference.span == pytest.approx(2.0)


def test_neuralfoil_polar_naca0012():
    from vortexhub.core.geometry.airfoil import neuralfoil_polar

    p = neuralfoil_polar("naca0012", 1.7e6, alpha_deg=[-4.0, -2.0, 0.0, 2.0, 4.0])
    # symmetric section: no lift at zero incidence; lift slope within 10 % of thin-airfoil
    # theory (2π per rad); drag at zero lift ~0.005 at this Reynolds number (XFOIL, Ncrit 9:
    # 0.0054 at Re 1e6 on airfoiltools.com)
    assert abs(p.cl_at(0.0)) < 5e-3
    assert p.cl_at(np.radians(2.0)) == pytest.approx(2 * np.pi * np.radians(2.0), rel=0.1)
    assert 0.003 < p.cd_at(0.0) < 0.008
    assert p.alpha_from_cl(p.cl_at(np.radians(2.0))) == pytest.approx(np.radians(2.0))


def test_engine_settings_freestream_given_once():
    from vortexhub.core.config.engine import EngineSettings

    e = EngineSettings(freestream_N=(5.0, 0.0, 0.0))
    assert e.freestream_N == (5.0, 0.0, 0.0)  # the one home; the engine passes it to the VPM
    with pytest.raises(ValidationError, match="give the freestream once, as engine.freestream_N"):
        EngineSettings(vpm={"freestream_N": (4.0, 0.0, 0.0)})


def test_scenario_errors_name_the_key():
    from vortexhub.core.config import ConfigError, load_scenario

    with pytest.raises(ConfigError) as err:
        load_scenario("swept_wing", ["engine.vehicle.surfaces.wing.n_spam=3",
                                     "engine.vehicle.surfaces.wing.n_span=11"])
    text = str(err.value)
    assert "engine.vehicle.surfaces.wing.n_spam" in text
    assert "even n_span" in text
