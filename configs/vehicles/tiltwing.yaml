# Vahana-like tandem tilt-wing eVTOL (after FLOWUnsteady's examples/vahana/vahana_vehicle.jl,
# geometry of Droandi, Syal & Bower 2018), at reduced fidelity: two tilting systems, each a
# whole wing with a rotor at either tip.
#
# Body frame B: x forward, y right, z down, origin at the CG (the reference point). The
# surfaces and rotors are drawn in cruise (tilt 0); vehicle/tilt/main and vehicle/tilt/tandem
# turn each wing with its rotors nose up about its quarter-chord line (90 deg: hover, thrust
# up, the chord vertical).
#
# - tandem (front) wing: span 5.86 m, chord 0.617 m (AR 9.5, FLOWUnsteady's b_tw = b_w,
#   AR_tw = 9.5), area 3.61 m^2: the smaller wing, low on the fuselage;
# - main (rear) wing: span 5.86 m, chord 0.792 m (AR 7.4), area 4.64 m^2, high on the
#   fuselage (FLOWUnsteady: l_pos_w = 0.95 l_f - c_w, h_pos_w = 0.9 h_f, tandem 0.05 l_f,
#   0.15 h_f, l_f = 5.86 m, h_f = 1.873 m; here the CG is 3.34 m behind the nose and 0.9 m
#   above the fuselage's bottom);
# - both wings at 14 deg incidence (FLOWUnsteady's twist_r_w = twist_r_tw = 14 deg: at 15 m/s
#   the lattice's CL ~ 1.2 on the 8.25 m^2 lifts ~1.3 kN, the mass below), NACA 4412 polar
#   (Re 1.5e6) for the parasitic drag; lattice solve, 20 strips each (FLOWUnsteady: 48, 96);
# - four rotors, R = 0.75 m, 5 blades (the APC 10x7 blade scaled, rotors/vahana/SOURCES.md),
#   7 elements per blade (FLOWUnsteady's n_rotor = 7), one at each wing tip, hub ahead of the
#   leading edge by 0.175 c (main) and 0.10 c (tandem) as FLOWUnsteady's xoc_offset, thrust
#   along +x_B in cruise. Rotation "inboard up" (against the tip vortex): right rotors CW,
#   left rotors CCW seen from behind. FLOWUnsteady's Vahana has 2 rotors per side on each
#   wing, stacked rotors, winglets, the rotors' 10 deg out-tilt and a dihedral; left out here.
# - rotor systems: main (the rear wing's two rotors) and tandem (the front wing's), each its
#   own rpm and collective (vehicle/rpm/<system>, vehicle/collective/<system>); the defaults
#   below are the hover values, which a maneuver's schedule replaces.
#
# CG: where the hover thrusts balance in pitch with the tandem rotors at 0.75 the main rpm
# (FLOWUnsteady's r_RPMh_tw): T_tandem / T_main = 0.75^2, lever arms 2.897 m (tandem hinge)
# and 1.629 m (main hinge), 2.897 * 0.5625 = 1.629.
# Mass: 130 kg, what the four rotors lift in hover at the default rpm (main 1000, tandem
# 750 RPM): 1.29-1.31 kN measured over the first 0.24 s of tiltwing_transition (CT 0.23 per
# main rotor, 5 blades, solidity ~0.24); a subscale of Vahana's ~800 kg. Inertia of a
# 5.9 m x 5.9 m x 1.9 m vehicle of that mass (estimates, for free flight).
name: tiltwing
surfaces:
  tandem:
    span: 5.86
    chord: 0.6168               # 5.86 / 9.5
    twist_root_deg: 14.0
    twist_tip_deg: 14.0
    n_span: 20
    position_B: [3.051, 0.0, 0.62]   # root leading edge [m]
    airfoil: {polar: vehicles/rotors/vahana/n4412-1500000.csv}
  main:
    span: 5.86
    chord: 0.7919               # 5.86 / 7.4
    twist_root_deg: 14.0
    twist_tip_deg: 14.0
    n_span: 20
    position_B: [-1.431, 0.0, -0.79]
    airfoil: {polar: vehicles/rotors/vahana/n4412-1500000.csv}
rotors:
  tandem_right:
    file: vehicles/rotors/vahana/vahana.csv
    n_elements: 7
    spacing: linear
    spacing_ratio: 0.2          # tip / hub element length (FLOWUnsteady's propellers: 1/5)
    sense: CW
    position_B: [3.113, 2.93, 0.62]
    axis_B: [1.0, 0.0, 0.0]
    system: tandem
  tandem_left:
    file: vehicles/rotors/vahana/vahana.csv
    n_elements: 7
    spacing: linear
    spacing_ratio: 0.2
    sense: CCW
    position_B: [3.113, -2.93, 0.62]
    axis_B: [1.0, 0.0, 0.0]
    system: tandem
  main_right:
    file: vehicles/rotors/vahana/vahana.csv
    n_elements: 7
    spacing: linear
    spacing_ratio: 0.2
    sense: CW
    position_B: [-1.292, 2.93, -0.79]
    axis_B: [1.0, 0.0, 0.0]
    system: main
  main_left:
    file: vehicles/rotors/vahana/vahana.csv
    n_elements: 7
    spacing: linear
    spacing_ratio: 0.2
    sense: CCW
    position_B: [-1.292, -2.93, -0.79]
    axis_B: [1.0, 0.0, 0.0]
    system: main
rotor_systems:
  main: {rpm: 1000, collective: 0.0}
  tandem: {rpm: 750, collective: 0.0}
tilting:
  # hinge on the quarter-chord line of each wing (FLOWUnsteady's pivot_w = 1/4)
  tandem: {surfaces: [tandem, tandem_right, tandem_left], hinge_point_B: [2.897, 0.0, 0.62],
           hinge_axis_B: [0.0, 1.0, 0.0]}
  main: {surfaces: [main, main_right, main_left], hinge_point_B: [-1.629, 0.0, -0.79],
         hinge_axis_B: [0.0, 1.0, 0.0]}
# coefficients of the whole vehicle on the main wing (the engine's default would be the first
# surface, the tandem)
reference: {area: 4.6404, chord: 0.7919, span: 5.86, point_B: [0.0, 0.0, 0.0]}
mass:
  mass: 130.0
  cg_B: [0.0, 0.0, 0.0]
  principal: [390.0, 290.0, 640.0]     # Ixx, Iyy, Izz [kg m^2], estimates
