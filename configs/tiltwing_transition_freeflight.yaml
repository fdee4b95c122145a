# The tandem tilt-wing eVTOL (vehicles/tiltwing.yaml, 130 kg) from hover through the transition
# in JSBSim free flight: a schedule of tilt, rpm, collective and pitch is fed forward and an FMU
# holds altitude and pitch attitude around it; the speed is what the tilted rotors give (no
# speed loop). Look at the schedule first: vortexhub plot-maneuver tiltwing_transition_freeflight.
#
# Chain (docs/maneuvers.md section 5): schedule (prescribed plugin, state: false: JSBSim owns the
# state) -> ctrl/tilt_ff/*, ctrl/rpm_ff/*, ctrl/pitch_sp and vehicle/collective/* -> hold (the
# shipped tiltwing_hold FMU, built from C on first use; docs/fmu.md "Tilt-wing hold"):
# altitude PID -> a vertical force, pitch PID -> a pitch moment, each allocated by a least
# weighted norm to the two rotor systems' speeds (all of it in hover) and the two wings' tilts
# (more of it as the dynamic pressure grows, within +-10 deg of the schedule, pitch first),
# through 0.05 s actuator lags -> vehicle/rpm/main, tandem and vehicle/tilt/main, tandem -> the
# aero engine -> aero/force_B, moment_B -> JSBSim (6-DOF, mass and inertia from the vehicle's
# mass: block). Until release_time the hold loads cancel gravity while the rotor wakes develop.
# One rate: run.dt = 3 ms for the engine, JSBSim and the FMU.
#
# Schedule: tiltwing_transition's tilt and collective columns to 1.75 s and its pitch column as
# the set point; for a vehicle that accelerates on its own thrust the rotor speeds are held
# longer (950/713 rpm at 1.75 s, 850/638 at 2.5 s, 700/525 at 3.25 s, the cruise 600/450 at
# 4.0 s: with tiltwing_transition's rpm it reached only 11-12 m/s and sank 1.8 m), and the
# cruise tilts trim the pitch and add lift: at equal tilt the tandem (front) wing lifts at CL
# 1.13 against the main wing's 0.73, a nose-up moment of ~0.87 kN m at 15 m/s (the vehicle is
# also statically unstable in pitch in cruise, docs/maneuvers.md), and the wings carry 78 % of
# the weight; main +7 deg / tandem -2 deg take the moment out and add the lift (lift slope x
# area x arm, at 15 m/s).
#
# Measured here (the full default run, 2026-12-18, 2-core AMD EPYC Zen 3, idle): status OK,
# 1333 steps, 697 s wall (11.6 min; 0.52 s per step); transition_altitude_loss_m 0.60 (a sink
# at 11-13.5 m/s, 2.5-3.6 s, until the altitude loop's tilts and integral make up the lift;
# climbing back at the end), transition_altitude_gain_m 0.05,
# transition_peak_pitch_excursion_deg 2.15 (pitch -4.24 ... +2.15 deg against the set point's
# -4 ... 0), transition_end_speed_mps 13.4 (level from 3.3 s: the wings at CL ~1.3 drag more
# than at the prescribed case's 15 m/s trim, for which the 600/450 rpm were set);
# at the end main/CL 1.31, tandem/CL 0.94 (on 15 m/s), rotors CT 0.10 main, 0.08 tandem.
#
# Aero numerics: tiltwing_transition's reduced fidelity (7-element blades, 20-strip wings, 1
# particle per node and step, sigma 0.15 m, Euler, FMM 1e-3, a body box and 20000 particles at
# most), so the default run stays within its 30-minute budget on 2 cores.
#
# Figures (summary.json, the multirotor monitor's transition window 0.25-4.0 s):
# transition_altitude_loss_m (largest drop below the altitude at the window's start),
# transition_altitude_gain_m, transition_peak_pitch_excursion_deg (largest |pitch - pitch_sp|),
# transition_pitch_min_deg / max_deg, transition_end_speed_mps; and, as in tiltwing_transition,
# CL/CD of each wing and CT/CQ of each rotor (last 10 %). plots/multirotor_transition.png:
# altitude, pitch with its set point and speed vs time.
case: tiltwing_transition_freeflight
description: tilt-wing eVTOL transition in JSBSim free flight, schedules fed forward, FMU altitude and pitch hold
run: {name: tiltwing_transition_freeflight, dt: 3.0e-3, t_end: 4.0}
engine:
  # no rho: the engine takes JSBSim's atmo/rho (ISA at 30 m)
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
  schedule:
    use: prescribed
    config:
      state: false               # JSBSim owns the vehicle state; this plugin only the schedules
      schedule:
        columns: [t, tilt.main, tilt.tandem, rpm.main, rpm.tandem, collective.main,
                  collective.tandem, pitch]
        # [s]  [rad]  [rad]  [rev/min]  [rev/min]  [rad]  [rad]  [rad]
        rows:
          - [0.0,  90deg, 90deg, 1000, 750, 0deg, 0deg,   0deg]   # hover
          - [0.25, 90deg, 90deg, 1000, 750, 0deg, 0deg,   0deg]   # transition starts
          - [1.0,  75deg, 60deg, 1000, 750, 1deg, 2.5deg, -4deg]
          - [1.75, 35deg, 20deg, 950,  713, 4deg, 7.5deg, -2deg]
          - [2.5,  7deg, -2deg,  850,  638, 6.5deg, 12.5deg, 0deg]   # tilts at cruise
          - [3.25, 7deg, -2deg,  700,  525, 6.5deg, 12.5deg, 0deg]
          - [4.0,  7deg, -2deg,  600,  450, 6.5deg, 12.5deg, 0deg]   # cruise rpm
        interpolation: smooth
      publish_as:                # the feed-forward of the hold FMU (it publishes the commands)
        tilt.main: ctrl/tilt_ff/main
        tilt.tandem: ctrl/tilt_ff/tandem
        rpm.main: ctrl/rpm_ff/main
        rpm.tandem: ctrl/rpm_ff/tandem
        pitch: ctrl/pitch_sp
  fdm:
    use: jsbsim
    config:
      earth: flat
      # mass properties: the mass: block of the engine's vehicle (resource vehicle/mass)
      initial: {altitude: 30.0, v_N: [0, 0, 0], euler: [0, 0, 0]}
      release_time: 0.15                     # [s] 2.5 revolutions of wake before free flight
  hold:
    use: fmu
    config:
      fmu: tiltwing_hold
      fmi_version: 2
      step: 0.003                   # [s] = run.dt
      # altitude omega_n 3 rad/s, zeta 0.9; pitch omega_n 6 rad/s, zeta 0.8 (hover, rigid),
      # its integral fast (ki 30, up to 6 rad/s2 = 1.7 kN m) for the trim moment of the
      # unstable cruise; the pitch damping on the set point's rate too (setpoint_rate_weight
      # 1: the schedule's pitch is smooth). tilt_authority 0.1745 rad = 10 deg. kT: hover at CT 0.238 (main, 1000 rpm) and 0.23 (tandem, 750 rpm);
      # cruise at CT 0.043 and 0.025 (tiltwing_transition at 15 m/s; rho 1.225, D 1.5 m).
      # CLa_S: the lattice's lift slope 2 pi AR / (AR + 2) times the wing area. Actuators:
      # first-order lags of 0.05 s on the rpm and tilt corrections (without the tilt lag the
      # wings' pitching-rate lift closes a step-to-step loop: measured, it diverged at 1.9 s).
      parameters: {mass: 130.0, Iyy: 290.0, kp_z: 9.0, ki_z: 3.0, kd_z: 5.4,
                   kp_pitch: 36.0, ki_pitch: 30.0, kd_pitch: 9.6, alpha_int_max: 6.0,
                   kT_hover_main: 4.10e-4, kT_cruise_main: 7.4e-5,
                   kT_hover_tandem: 3.96e-4, kT_cruise_tandem: 4.3e-5,
                   x_main: -1.629, z_main: -0.79, x_tandem: 2.897, z_tandem: 0.62,
                   CLa_S_main: 22.7, CLa_S_tandem: 18.8, thrust_weight: 1.0,
                   tilt_scale: 0.1, tilt_authority: 0.1745, rpm_min: 100.0, rpm_max: 1500.0,
                   rpm_tau: 0.05, tilt_tau: 0.05, setpoint_rate_weight: 1.0}
      inputs:
        z_sp: {function: 0.0, signal: ctrl/z_sp, unit: m}   # hold the start altitude
        z: {signal: vehicle/position_N, index: 2}
        vz: {signal: vehicle/v_N, index: 2}
        pitch_sp: ctrl/pitch_sp
        pitch: {signal: vehicle/euler, index: 1}
        q: {signal: vehicle/omega_B, index: 1}
        airspeed: fdm/airspeed
        rho: atmo/rho
        tilt_ff_main: ctrl/tilt_ff/main
        tilt_ff_tandem: ctrl/tilt_ff/tandem
        rpm_ff_main: ctrl/rpm_ff/main
        rpm_ff_tandem: ctrl/rpm_ff/tandem
      outputs:
        rpm_main: vehicle/rpm/main
        rpm_tandem: vehicle/rpm/tandem
        tilt_main: vehicle/tilt/main
        tilt_tandem: vehicle/tilt/tandem
        force_up_cmd: ctrl/force_up_cmd
        moment_cmd: ctrl/moment_cmd
  monitor: {use: monitors}       # CL/CD of each wing (and every aero/ scalar) vs time
  rotor:
    use: rotor_monitor
    config: {rotors: [main_right, main_left, tandem_right, tandem_left], average_revs: 2}
  flight:
    use: multirotor_monitor
    config:
      rotors: [main_right, main_left, tandem_right, tandem_left]
      transition: {t0: 0.25, t1: 4.0, pitch_setpoint: ctrl/pitch_sp}
  vtk: {use: vtk, config: {every: 25}}
