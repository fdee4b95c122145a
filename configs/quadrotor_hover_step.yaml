# Quadrotor free flight under its own cascaded controllers (FMUs), rotor wakes in the VPM:
# from hover trim a 1 m climb step, then a 2 m lateral step (east).
#
# Vehicle: configs/vehicles/quadrotor.yaml (1.2 kg, four DJI 9443 rotors on a 0.45 m X frame,
# PX4 numbering, each rotor its own rotor system m1..m4). JSBSim flies it in 6-DOF under the
# engine's loads (rotor thrusts, the blades' in-plane forces and so the rotors' reaction
# torques, the body drag), as in glider_freeflight; until release_time the hold loads cancel
# gravity while the rotor wakes develop.
#
# Controllers (shipped FMUs built from C at first use, docs/fmu.md "Quadrotor controllers"):
# quad_position (altitude PID with hover feed-forward, position P -> velocity PI, tilt limit)
# -> quad_attitude (attitude PID per unit inertia) -> quad_mixer (X-frame allocation inverse,
# saturation) -> motor_lag (first-order rotor-speed lag) -> vehicle/rpm/m1..m4.
# Multi-rate: run.dt = 0.5 ms is the rate of JSBSim and the controllers (2 kHz); the aero engine
# steps every 2 ticks (period 2: 1 ms, 36 deg of rotor turn at 6000 rpm, 10 steps per
# revolution), its loads held in between.
#
# Aero numerics (reduced fidelity, chosen from prescribed-hover probes at 6000 rpm, 10
# revolutions, docs/multirotor.md "Numerics"): 8 blade elements, 10 steps per revolution, 3
# particles per node and step with cores sigma = 0.035 m (overlap 1.4 of the tip's particle
# spacing; FLOWUnsteady's rule 2.125 * 2 pi R / 30 = 0.053 m over-predicts CT by 19 % here: a
# fat core cuts the tip vortex's downwash), Euler steps, no particles for circulation changes
# below 0.5 % of the blades' (min_gamma), the wake kept in a body box reaching 0.31 m (2.6 R)
# below the rotors. One isolated rotor at these numerics: CT 0.0777 (+8 % on the experiment's
# 0.072). With 1 particle per step (0.0770 in steady hover) the rotors' thrust jumps by tens
# of % within a revolution once their rpm differ: too lumpy a wake for a controlled flight.
# Known limit (docs/multirotor.md "Status"): after ~13 revolutions the four wakes develop a
# front/rear thrust split (each rotor's thrust varies by 14-37 % std/mean in the closed loop);
# the loop holds against it (measured on these defaults: alt_steady_state_error_m 0.008,
# lateral_steady_state_error_m 0.072 at 3.85 s; 67 min wall on one thread, the cores shared).
# engine.vpm.sfs.model=dynamic damps the split ~4x for ~2x cost.
# Higher fidelity: --set plugins.aero.period=1 (20 steps per revolution) with
# engine.wake.sigma=0.0175 and engine.vpm.integrator=rk3 (about 8x the cost).
#
# Figures (summary.json, the multirotor monitor): hover_rpm vs hover_rpm_isolated (thrust =
# weight at the isolated-rotor CT), thrust_fluctuation_pct; climb_* and lateral_* rise time,
# overshoot, settling time, steady-state error [m] (alt = climb: alt_steady_state_error_m).
case: quadrotor_hover_step
description: quadrotor under FMU controllers in JSBSim free flight, VPM rotor wakes (climb + lateral step)
run: {name: quadrotor_hover_step, dt: 5.0e-4, t_end: 3.85}
engine:
  # no rho: the engine takes JSBSim's atmo/rho (ISA at 20 m)
  vehicle: {include: vehicles/quadrotor.yaml}
  particles_every: 200          # [engine steps] aero/particles in the MCAP every 0.2 s
  wake:
    p_per_step: 3
    sigma: 0.035
    min_gamma: 0.002            # [m^2/s] 0.5 % of the blade circulation: no particles for
                                # the unsteady shedding of a rotor in steady flight
    control: {box_B: {min: [-0.45, -0.45, -0.25], max: [0.45, 0.45, 0.28]}}
  vpm: {integrator: euler, relaxation: pedrizzetti, evaluator: {mode: auto, accuracy: 1.0e-3}}
plugins:
  aero: {period: 2}
  fdm:
    use: jsbsim
    config:
      earth: flat
      # mass properties: the mass: block of the engine's vehicle (resource vehicle/mass)
      initial: {altitude: 20.0, v_N: [0, 0, 0], euler: [0, 0, 0]}
      release_time: 0.1                      # [s] 10 revolutions of wake before free flight
  pos:
    use: fmu
    config:
      fmu: quad_position
      fmi_version: 2
      step: 0.0005                  # [s] = run.dt (the FMU's default 0.01 s is informative)
      # altitude: omega_n 4 rad/s, zeta 0.9; position 2 1/s -> velocity PI 5 1/s
      parameters: {mass: 1.2, kp_z: 16.0, ki_z: 4.0, kd_z: 7.2, kp_xy: 2.0, v_xy_max: 3.0,
                   kp_vxy: 5.0, ki_vxy: 1.0, tilt_max: 0.5236, thrust_min: 2.0,
                   thrust_max: 24.0}
      inputs:
        x_sp: {function: 0.0, signal: ctrl/x_sp, unit: m}
        y_sp: {function: {type: step, t_step: 1.85, before: 0.0, after: 2.0},
               signal: ctrl/y_sp, unit: m}
        z_sp: {function: {type: step, t_step: 0.35, before: 0.0, after: -1.0},
               signal: ctrl/z_sp, unit: m}
        yaw_sp: {function: 0.0}
        x: {signal: vehicle/position_N, index: 0}
        y: {signal: vehicle/position_N, index: 1}
        z: {signal: vehicle/position_N, index: 2}
        vx: {signal: vehicle/v_N, index: 0}
        vy: {signal: vehicle/v_N, index: 1}
        vz: {signal: vehicle/v_N, index: 2}
      outputs:
        thrust: ctrl/thrust
        roll_cmd: {signal: ctrl/euler_sp, index: 0, shape: [3]}
        pitch_cmd: {signal: ctrl/euler_sp, index: 1, shape: [3]}
        yaw_cmd: {signal: ctrl/euler_sp, index: 2, shape: [3]}
  att:
    use: fmu
    config:
      fmu: quad_attitude
      fmi_version: 2
      step: 0.0005                  # [s] = run.dt (the FMU's default 0.01 s is informative)
      # omega_n 15 rad/s, zeta 0.7 on roll and pitch (3x the velocity loop)
      parameters: {Ixx: 0.01248, Iyy: 0.01248, Izz: 0.02382, kp_roll: 225.0, ki_roll: 20.0,
                   kd_roll: 21.0, kp_pitch: 225.0, ki_pitch: 20.0, kd_pitch: 21.0}
      inputs:
        roll_sp: {signal: ctrl/euler_sp, index: 0, shape: [3]}
        pitch_sp: {signal: ctrl/euler_sp, index: 1, shape: [3]}
        yaw_sp: {signal: ctrl/euler_sp, index: 2, shape: [3]}
        roll: {signal: vehicle/euler, index: 0}
        pitch: {signal: vehicle/euler, index: 1}
        yaw: {signal: vehicle/euler, index: 2}
        p: {signal: vehicle/omega_B, index: 0}
        q: {signal: vehicle/omega_B, index: 1}
        r: {signal: vehicle/omega_B, index: 2}
      outputs:
        tau_x: {signal: ctrl/tau_B, index: 0, shape: [3]}
        tau_y: {signal: ctrl/tau_B, index: 1, shape: [3]}
        tau_z: {signal: ctrl/tau_B, index: 2, shape: [3]}
  mixer:
    use: fmu
    config:
      fmu: quad_mixer
      fmi_version: 2
      step: 0.0005                  # [s] = run.dt (the FMU's default 0.01 s is informative)
      # k_T, k_Q of the engine's own rotor at these numerics (prescribed hover at 6000 rpm:
      # CT 0.077 isolated, about 3 % less in the quadrotor; CQ 0.0041 at rho 1.225):
      # T = k_T rpm^2, Q = k_Q rpm^2
      parameters: {arm_length: 0.225, k_T: 8.47e-8, k_Q: 1.11e-9, rpm_min: 1000.0,
                   rpm_max: 9000.0}
      inputs:
        thrust: ctrl/thrust
        tau_x: {signal: ctrl/tau_B, index: 0, shape: [3]}
        tau_y: {signal: ctrl/tau_B, index: 1, shape: [3]}
        tau_z: {signal: ctrl/tau_B, index: 2, shape: [3]}
      outputs: {rpm_1: ctrl/rpm_cmd/m1, rpm_2: ctrl/rpm_cmd/m2, rpm_3: ctrl/rpm_cmd/m3,
                rpm_4: ctrl/rpm_cmd/m4}
  motors:
    use: fmu
    config:
      fmu: motor_lag
      fmi_version: 2
      step: 0.0005                  # [s] = run.dt (the FMU's default 0.01 s is informative)
      parameters: {tau: 0.03, rpm_start: 5894.0}   # [s]; start at the hover speed of k_T
      inputs: {rpm_cmd_1: ctrl/rpm_cmd/m1, rpm_cmd_2: ctrl/rpm_cmd/m2,
               rpm_cmd_3: ctrl/rpm_cmd/m3, rpm_cmd_4: ctrl/rpm_cmd/m4}
      outputs: {rpm_1: vehicle/rpm/m1, rpm_2: vehicle/rpm/m2, rpm_3: vehicle/rpm/m3,
                rpm_4: vehicle/rpm/m4}
  quad:
    use: multirotor_monitor
    config:
      rotors: [r1, r2, r3, r4]
      isolated_CT: 0.072            # Zawodny & Boyd (2016), DJI 9443 at 5400 rpm
      hover: {t0: 0.15, t1: 0.35}
      steps:
        alt: {setpoint: ctrl/z_sp, axis: 2, sign: -1, t_step: 0.35, t_end: 1.85}
        lateral: {setpoint: ctrl/y_sp, axis: 1, t_step: 1.85, t_end: 3.85}
  vtk: {use: vtk, config: {every: 400}}     # particles and blades for ParaView every 0.2 s
