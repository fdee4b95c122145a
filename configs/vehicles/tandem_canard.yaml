# The Weber & Brebner wing behind a canard of half its span, 0.75 span upstream (root leading
# edges 1.867 m apart), both 45-degree swept, same chord. The canard pitches about its root
# leading edge (tilting system "canard"); its mean incidence is zero (offset -4.2 deg against
# the vehicle's 4.2 deg) so that the main wing's mean loading is that of the isolated wing.
name: tandem_canard
surfaces:
  wing:
    span: 2.489
    chord: 0.4978
    sweep_deg: 45.0
    n_span: 40
    airfoil: {polar: vehicles/airfoils/xf-rae101-il-1000000.csv, drag: pressure}
  canard:
    span: 1.2445
    chord: 0.4978
    sweep_deg: 45.0
    n_span: 20
    position_B: [1.867, 0.0, 0.0]
    airfoil: {polar: vehicles/airfoils/xf-rae101-il-1000000.csv, drag: pressure}
tilting:
  canard: {surfaces: [canard], hinge_point_B: [1.867, 0.0, 0.0], hinge_axis_B: [0.0, 1.0, 0.0],
           offset_deg: -4.2}
reference: {area: 1.2390, chord: 0.4978, span: 2.489, point_B: [0.0, 0.0, 0.0]}
