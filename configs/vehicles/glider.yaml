# A small statically stable glider for free flight (configs/glider_freeflight.yaml): a straight
# AR-10 wing with 3 deg incidence and dihedral, and a horizontal tail 0.85 m behind it.
# The body reference point (B origin) is at the CG (to 3 mm). Tail volume S_t l_t / (S c) = 0.77; the
# lifting-line estimate of the neutral point is 0.06 m behind the CG (static margin ~ 0.3 c).
name: glider
surfaces:
  wing:
    span: 2.0                   # [m] tip to tip
    chord: 0.2                  # [m]
    position_B: [0.07, 0.0, 0.0]   # root leading edge: quarter chord 0.02 m ahead of the CG
    twist_root_deg: 3.0         # incidence (about the quarter chord)
    twist_tip_deg: 3.0
    dihedral_deg: 3.0
    n_span: 20
    airfoil: {neuralfoil: naca0012, reynolds: 1.6e5}
  htail:
    span: 0.6                   # [m]
    chord: 0.12                 # [m]
    position_B: [-0.80, 0.0, -0.05]   # 5 cm above the wing plane (z down)
    n_span: 8
    airfoil: {neuralfoil: naca0012, reynolds: 1.0e5}
reference: {area: 0.4, chord: 0.2, span: 2.0, point_B: [0.0, 0.0, 0.0]}
# Mass properties (vortexhub.core.config.mass.MassProperties): wing spar and skin as a box,
# nose ballast and tail as point masses; the CG comes out 3 mm above the reference point
# (JSBSim carries the offset: the loads act at the reference point).
mass:
  components:
    - {type: box, mass: 1.0, center_B: [-0.03, 0.0, 0.0], size: [0.2, 2.0, 0.02]}   # wing
    - {type: point, mass: 0.73, position_B: [0.35, 0.0, 0.02]}    # nose ballast, electronics
    - {type: point, mass: 0.27, position_B: [-0.835, 0.0, -0.074]} # tail surfaces and boom end
