"""Wing tips in the particle wake with the default near field (issue 13 item 1).

Cases and figures: ``benchmarks/wing_near_field.py`` (span 2 m, 40 elements, one chordwise
panel, flat plate, α = 4°, steady start, V Δt a quarter root chord, wake 2 spans) and
docs/theory_wing.md "Wake near field".

References
----------
- The same-mesh rigid-wake lattice (straight legs 1000 spans long): CL and the spanwise shape
  cl/CL. Tolerances: the issue's 2 % on CL and 3 % on the shape over all strips but the two
  tip strips (measured with the default: CL +0.05 % to +0.8 %, shape within 0.6 %, on uniform
  and cosine spacing).
- Span efficiency in the Trefftz plane (``wing_near_field.trefftz_e``: the loading's own
  induced drag, a planar wake, integrated exactly), where Munk's e <= 1 applies: the issue's
  0.97 <= e <= 1.00 for the elliptic wings, e <= 1 for the rectangular wing. The
  near-field Kutta–Joukowski e is not the issue's measure: it converges as 1/n and with the
  wake's length (the rigid lattice's own is 1.02-1.05 on these meshes), and it is asserted
  against that lattice's (legs as long as the particle wake) within 0.02.
- ``mode: off`` is the fault as filed (e 1.56 at AR 8 on uniform spacing then; 1.29 since the
  shed vortex sits a quarter step behind the trailing edge); the default needs no setting for
  either spacing (no per-case tuning).
- Tapered wing (taper 0.3): the chord rule's tip strip cl/CL converges as its chord fraction
  f_c halves (0.5, 0.25, 0.125, 0.0625: 0.7075, 0.7026, 0.7014, 0.7015, each change smaller
  than the one before), to within 0.01 of the rigid lattice's 0.7027 (the free wake's limit
  is not the rigid wake's: 0.0012 apart), and the default (filaments, 0.7014) sits within
  0.002 of the finest core.
"""

import pytest
from wing_near_field import run_case

pytestmark = pytest.mark.validation


@pytest.mark.parametrize("spacing", ["uniform", "cosine"])
@pytest.mark.parametrize("case", ["ell8", "ell4"])
def test_elliptic_wing_with_the_default_near_field(case, spacing):
    on = run_case(case, "filaments", 40, spacing, 2.0, {})
    assert abs(on["dCL_lat"]) < 0.02
    assert abs(on["flat_vs_lat"]) < 0.03
    assert 0.97 <= on["e_T"] <= 1.0  # the span efficiency, in the Trefftz plane
    assert abs(on["e"] - on["e_lat_L"]) < 0.02
    if spacing == "uniform":
        off = run_case(case, "off", 40, spacing, 2.0, {})
        # the fault as filed in issue 13 (e 1.56 at AR 8 then; since the shed vortex sits a
        # quarter step behind the trailing edge, wake.te_offset, 1.29 and 1.28, CL +8 % / +21 %)
        assert off["e"] > 1.2 and off["dCL_lat"] > 0.05
        assert off["e_T"] < on["e_T"]


def test_rectangular_wing_with_the_default_near_field():
    on = run_case("rect8", "filaments", 40, "uniform", 2.0, {})
    assert abs(on["dCL_lat"]) < 0.02
    assert on["flat_vs_lat"] < 0.03
    assert on["e_T"] <= 1.0  # Munk, planar wake (Trefftz plane)


def test_tapered_tip_loading():
    on = run_case("taper", "filaments", 40, "uniform", 2.0, {})
    assert abs(on["tip"] - on["tip_lat"]) < 0.01
    tips = [run_case("taper", "chord", 40, "uniform", 2.0,
                     {"chord_fraction": fc, "max_per_step": 64})["tip"]
            for fc in (0.5, 0.25, 0.125, 0.0625)]
    steps = [abs(b - a) for a, b in zip(tips, tips[1:], strict=False)]
    assert steps[0] > steps[1] > steps[2]  # converging as the cores shrink
    assert abs(tips[-1] - on["tip_lat"]) < 0.01
    assert abs(on["tip"] - tips[-1]) < 0.002  # the default at the small-core limit
