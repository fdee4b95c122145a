# Tandem tilt-wing eVTOL (vehicles/tiltwing.yaml, Vahana-like: two tilting wings, a rotor at
# each wing tip) from hover through the transition to cruise at 15 m/s, in prescribed
# kinematics: velocity, pitch attitude, the two wings' tilt, the two rotor systems' rpm and
# collective pitch, all from the one schedule table below (docs/maneuvers.md; look at it
# before a run: vortexhub plot-maneuver tiltwing_transition).
#
# Phases (after FLOWUnsteady's examples/vahana maneuver, its 3 s transition of a 30 s flight,
# here alone): hover hold 0-0.25 s; transition 0.25-2.5 s: the tandem (front) wing tilts
# ahead of the main wing (as FLOWUnsteady's angle_tandem leads angle_main), the vehicle
# pitches 4 deg nose down and sinks at up to 0.5 m/s while it accelerates, the rpm rises
# 10 % and then falls to 60 % of hover while the collective rises (cruise J = V/(nD) = 1.0
# main, 1.33 tandem); cruise 2.5-3.0 s. The tandem rotors turn at 0.75 of the main rpm
# throughout (FLOWUnsteady's r_RPMh_tw). Cruise collective: main 5 deg, tandem 10 deg, near
# zero net axial force at 15 m/s (estimated from a 90-step cruise run at 10 deg/12.5 deg:
# +124 N; thrust ~ (collective - zero-thrust collective)).
# Interpolation smooth: C1 (monotone cubic Hermite, zero rate at the held phases), so the
# accelerations and the tilt rates stay finite.
#
# Reduced fidelity by default (the budget: at most 30 minutes on 2 cores):
#   dt 3 ms (18 deg per step at the hover 1000 RPM, 19.8 deg at the 1100 RPM peak), 1000
#   steps; blades of 7 elements, wings of 20 strips; 1 trailing particle per node and step,
#   cores sigma 0.15 m (R/5; overlap sigma/spacing 0.64 at the tip in hover); Euler, the
#   FMM evaluator at accuracy 1e-3; the wake kept in a body box (8 m aft, 4.5 m below and
#   sideways) and capped at the 20000 strongest particles (reached after ~55 steps, 0.17 s).
# Measured here (H2, 2026-12-17, 2 cores shared with 5 other jobs, load average 6-8):
#   CPU time per step at the particle cap 1.33 s in hover, 1.42 s in cruise (process CPU,
#   both threads); wall 3.2-3.5 s per step under that load. Projection of the default run:
#   ~1400 CPU-s, i.e. 12-24 min wall on 2 idle cores (2 threads perfectly parallel ... one
#   thread), ~55 min under the load it was measured in.
# Higher fidelity, one key away: --set run.dt=1.5e-3 (9 deg per step, 2000 steps, cores
#   overlapping 1.3x at the tip; ~2x the wall time). For a longer kept wake add
#   --set engine.wake.control.max_particles=60000 (the cost per step grows about with it).
#
# Outputs: summary.json (means over the last 10 %, i.e. cruise: main/CL, tandem/CL, CD, and
# per rotor <rotor>/CT, CQ, CP, eta over the last 2 revolutions), monitor_history.csv (every
# tick: aero/<wing>/CL, CD, Cm and aero/<rotor>/CT, CQ, CP, J, thrust, torque, rpm ...),
# rotor_history.csv, plots/ (aero_coefficients.png: CL and CD of each wing vs time;
# rotor_CT_<rotor>.png: CT and thrust vs revolution), vtk/ (particles.pvd, lifting_lines.pvd
# every 25 ticks for ParaView, z down) and run.mcap (every signal; CT and CQ vs time:
# vortexhub replay runs/<run>/run.mcap --plot aero/main_right/CT,aero/main_right/CQ).
# Hover (the first 0.25 s) thrust ~1.3 kN, the vehicle's mass: block (130 kg).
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
          - [1.0,  75deg, 60deg, 1100, 825, 1deg, 2deg,   4.0, 0.5, -4deg]
          - [1.75, 35deg, 20deg, 850,  640, 3deg, 6deg,  10.0, 0.3, -2deg]
          - [2.5,  0deg,  0deg,  600,  450, 5deg, 10deg, 15.0, 0.0,  0deg]   # cruise reached
          - [3.0,  0deg,  0deg,  600,  450, 5deg, 10deg, 15.0, 0.0,  0deg]
        interpolation: smooth
  monitor: {use: monitors}       # CL/CD of each wing (and every aero/ scalar) vs time
  rotor:
    use: rotor_monitor
    config: {rotors: [main_right, main_left, tandem_right, tandem_left], average_revs: 2}
  vtk: {use: vtk, config: {every: 25}}
