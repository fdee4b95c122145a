# Tandem tilt-wing eVTOL (vehicles/tiltwing.yaml, Vahana-like: two tilting wings, a rotor at
# each wing tip) from hover through the transition to cruise at 15 m/s, in prescribed
# kinematics: velocity, pitch attitude, the two wings' tilt, the two rotor systems' rpm and
# collective pitch, all from the one schedule table below (docs/maneuvers.md; look at it
# before a run: vortexhub plot-maneuver tiltwing_transition).
#
# Phases (after FLOWUnsteady's examples/vahana maneuver, its 3 s transition of a 30 s flight,
# here alone): hover hold 0-0.25 s; transition 0.25-2.5 s: the tandem (front) wing tilts
# ahead of the main wing (as FLOWUnsteady's angle_tandem leads angle_main), the vehicle
# pitches 4 deg nose down and sinks at up to 0.5 m/s while it accelerates, the rpm holds
# until 1 s and then falls to 60 % of hover while the collective rises (cruise J = V/(nD) =
# 1.0 main, 1.33 tandem); cruise 2.5-3.0 s. The tandem rotors turn at 0.75 of the main rpm
# throughout (FLOWUnsteady's r_RPMh_tw). Cruise collective main 6.5 deg, tandem 12.5 deg:
# zero net axial force at 15 m/s (measured below).
# Interpolation smooth: C1 (monotone cubic Hermite, zero rate at the held phases), so the
# accelerations and the tilt rates stay finite.
#
# Reduced fidelity by default (the budget: at most 30 minutes on 2 cores):
#   dt 3 ms (18 deg per step at the hover 1000 RPM), 1000 steps; blades of 7 elements, wings
#   of 20 strips; 1 trailing particle per node and step, cores sigma 0.15 m (R/5; overlap
#   sigma/spacing 0.64 at the tip in hover); Euler, the FMM evaluator at accuracy 1e-3; the
#   wake kept in a body box (8 m aft, 4.5 m below and sideways) and capped at the 20000
#   strongest particles (reached after ~55 steps, 0.17 s).
# Measured here (H2, 2026-12-17, the 2 cores shared with other jobs):
#   the full default run: 1000 steps, 1267 CPU-s (1.27 CPU-s per step: 1.10 in hover, 1.32
#   in the transition, 1.10 in cruise; process CPU of both numba threads), wall 1461 s
#   (24 min, 1.45 s per step) at a load average of 4-6; an earlier run of the same numerics,
#   niced under a load of 10-14, took 48 min. On 2 idle cores: 11-21 min (two threads
#   perfectly parallel ... one).
#   Figures of that run: hover (0.1-0.25 s) thrust 1.28 kN (the mass block, 130 kg: 1.27 kN),
#   CT 0.234 and CQ 0.0176 per main rotor, CT 0.230 per tandem rotor; cruise (last 10 %):
#   main/CL 0.68, CD 0.078, tandem/CL 1.09, CD 0.063 (on 15 m/s and each wing's area), lift
#   1.0 kN (78 % of the weight), net axial force 0.0 N; main rotors CT 0.048, CQ 0.0105,
#   eta 0.73 (J 1.0); tandem CT 0.030, CQ 0.0101, eta 0.63 (J 1.33). The transition is not
#   trimmed: vertical force up to 2.69 kN (2.1 g) at 1.5 s, where the lattice wings, which
#   do not stall, lift at 50-65 deg; axial force up to 0.96 kN (the 0 -> 15 m/s in 2.25 s).
# Higher fidelity, one key away: --set run.dt=1.5e-3 (9 deg per step, 2000 steps, cores
#   overlapping 1.3x at the tip; ~2x the wall time). For a longer kept wake add
#   --set engine.wake.control.max_particles=60000 (the cost per step grows about with it).
#
# Outputs: summary.json (means over the last 10 %, i.e. cruise: main/CL, tandem/CL, CD, and
# per rotor <rotor>/CT, CQ, CP, eta over the last 2 revolutions), monitor_history.csv (every
# tick: aero/<wing>/CL, CD, Cm and aero/<rotor>/CT, CQ, CP, J, thrust, torque, rpm ...),
# rotor_history.csv, plots/ (aero_coefficients.png: CL and CD of each wing vs time;
# rotor_CT_<rotor>.png: CT and thrust vs revolution), vtk/ (particles.pvd, lifting_lines.pvd
# every 25 ticks for ParaView, z down; 56 MB) and run.mcap (every signal, 59 MB; CT and CQ vs
# time: vortexhub replay runs/<run>/run.mcap --plot aero/main_right/CT,aero/main_right/CQ).
case: tiltwing_transition
description: Vahana-like tandem tilt-wing eVTOL from hover through the transition to cruise
run: {name: tiltwing_transition, dt: 3.0e-3, t_end: 3.0}
engine:
  rho: 1.225
  reference_speed: 15.0          # [m/s] the coefficients on the cruise speed (defined in hover)
  vehicle: {include: vehicles/tiltwing.yaml}
  wake:
    p_per_step: 1
    sigma: 0.15                  # [m] fixed: the wings shed into still air in hover
    control:
      box_B: {min: [-8.0, -4.5, -2.5], max: [4.5, 4.5, 4.5]}   # [m] about the CG, body axes
      max_particles: 20000
  particles_every: 25            # [ticks] aero/particles for the MCAP log and the VTK files
  vpm:
    integrator: euler
    relaxation: pedrizzetti
    evaluator: {mode: auto, accuracy: 1.0e-3, precision: auto}
plugins:
  kinematics:
    use: prescribed
    config:
      schedule:
        columns: [t, tilt.main, tilt.tandem, rpm.main, rpm.tandem, collective.main,
                  collective.tandem, velocity_N.0, velocity_N.2, pitch]
        # [s]  [rad]  [rad]  [rev/min]  [rev/min]  [rad]  [rad]  [m/s] north  [m/s] down  [rad]
        rows:
          - [0.0,  90deg, 90deg, 1000, 750, 0deg, 0deg,   0.0, 0.0,  0deg]   # hover
          - [0.25, 90deg, 90deg, 1000, 750, 0deg, 0deg,   0.0, 0.0,  0deg]   # transition starts
          - [1.0,  75deg, 60deg, 1000, 750, 1deg, 2.5deg, 4.0, 0.5, -4deg]
          - [1.75, 35deg, 20deg, 800,  600, 4deg, 7.5deg, 10.0, 0.3, -2deg]
          - [2.5,  0deg,  0deg,  600,  450, 6.5deg, 12.5deg, 15.0, 0.0, 0deg]  # cruise reached
          - [3.0,  0deg,  0deg,  600,  450, 6.5deg, 12.5deg, 15.0, 0.0, 0deg]
        interpolation: smooth
  monitor: {use: monitors}       # CL/CD of each wing (and every aero/ scalar) vs time
  rotor:
    use: rotor_monitor
    config: {rotors: [main_right, main_left, tandem_right, tandem_left], average_revs: 2}
  vtk: {use: vtk, config: {every: 25}}
