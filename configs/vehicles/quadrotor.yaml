# A ~1.2 kg quadcopter (DJI Phantom class) with four DJI 9443 rotors (2 blades, R = 0.12 m) on
# an X frame, 0.45 m motor to motor across the diagonal (arm 0.225 m from the centre).
#
# Body frame B (FRD): x forward, y right, z down; the CG is the reference point. Rotor numbering
# and senses follow PX4's "quad X" (seen from above): 1 front-right CCW, 2 rear-left CCW,
# 3 front-left CW, 4 rear-right CW; the mixer FMU (quad_mixer) uses the same numbering.
# vortexhub's sense is seen from behind the rotor, looking along its thrust (here: from below,
# looking up), so CCW seen from above is `sense: CW` here and vice versa
# (docs/theory_rotor.md "Geometry"). Each rotor is its own rotor system m1..m4 with its own
# speed signal vehicle/rpm/m<k> [rev/min], published by the controller (or a prescribed
# schedule); the systems have no rpm of their own, so `vortexhub check` refuses a scenario
# that forgets to drive one.
#
# Hover: T = m g / 4 = 2.94 N per rotor; with the isolated-rotor CT = 0.072 (Zawodny & Boyd
# 2016, propeller convention) at rho = 1.225 kg/m^3 that is 6010 rpm.
name: quadrotor
rotors:
  r1:                       # front-right
    file: vehicles/rotors/dji9443/DJI9443.csv
    n_elements: 8
    sense: CW                 # CCW seen from above
    position_B: [0.159099, 0.159099, -0.03]    # hub 3 cm above the CG
    axis_B: [0.0, 0.0, -1.0]
    system: m1
  r2:                       # rear-left
    file: vehicles/rotors/dji9443/DJI9443.csv
    n_elements: 8
    sense: CW                 # CCW seen from above
    position_B: [-0.159099, -0.159099, -0.03]    # hub 3 cm above the CG
    axis_B: [0.0, 0.0, -1.0]
    system: m2
  r3:                       # front-left
    file: vehicles/rotors/dji9443/DJI9443.csv
    n_elements: 8
    sense: CCW                 # CW seen from above
    position_B: [0.159099, -0.159099, -0.03]    # hub 3 cm above the CG
    axis_B: [0.0, 0.0, -1.0]
    system: m3
  r4:                       # rear-right
    file: vehicles/rotors/dji9443/DJI9443.csv
    n_elements: 8
    sense: CCW                 # CW seen from above
    position_B: [-0.159099, 0.159099, -0.03]    # hub 3 cm above the CG
    axis_B: [0.0, 0.0, -1.0]
    system: m4
rotor_systems: {m1: {}, m2: {}, m3: {}, m4: {}}
# the four rotor disks: area 4 pi R^2, chord D, span motor-to-motor + D
reference: {area: 0.180956, chord: 0.24, span: 0.69, point_B: [0.0, 0.0, 0.0]}
# frame, battery and electronics as a flat box; the motors as points under the hubs:
# Ixx = Iyy = 0.0114, Izz = 0.0208 kg m^2 (Phantom class: about 0.01 / 0.01 / 0.02)
mass:
  components:
    - {type: box, mass: 0.84, center_B: [0.0, 0.0, 0.0], size: [0.20, 0.20, 0.07]}
    - {type: point, mass: 0.09, position_B: [0.159099, 0.159099, -0.03]}
    - {type: point, mass: 0.09, position_B: [-0.159099, -0.159099, -0.03]}
    - {type: point, mass: 0.09, position_B: [0.159099, -0.159099, -0.03]}
    - {type: point, mass: 0.09, position_B: [-0.159099, 0.159099, -0.03]}
# the frame, arms, battery and landing gear as a bluff body (C_D ~ 1 on the projected areas)
body_drag: {cd_area_B: [0.012, 0.012, 0.05], point_B: [0.0, 0.0, 0.0]}
