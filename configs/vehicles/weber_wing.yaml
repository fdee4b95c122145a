# Weber & Brebner's 45-degree swept-back wing (RAE 101, 12 % thick), as in FLOWUnsteady's
# examples/wing and ../shared/validation/weber_brebner_swept_wing/SOURCES.md:
# span 98 in = 2.489 m, aspect ratio b/c = 5 (chord 0.4978 m), taper 1, no twist, no dihedral.
# The body origin (the reference point) is the root leading edge.
name: weber_wing
surfaces:
  wing:
    span: 2.489                 # [m] tip to tip
    chord: 0.4978               # [m]
    taper: 1.0
    sweep_deg: 45.0             # leading edge (= quarter chord at taper 1)
    n_span: 100                 # elements across the span (50 per half)
    spacing: uniform
    n_chord: 1                  # lifting line
    # XFOIL polar at Re 1e6; Cdp = pressure drag only: the experiment's loads come from
    # pressure taps, so skin friction is not part of its CD
    airfoil: {polar: vehicles/airfoils/xf-rae101-il-1000000.csv, drag: pressure}
reference: {area: 1.2390, chord: 0.4978, span: 2.489, point_B: [0.0, 0.0, 0.0]}
