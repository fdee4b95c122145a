# Quadrotor accelerating to 5 m/s forward flight and holding altitude, under its FMU controllers
# in JSBSim free flight, rotor wakes in the VPM: the vehicle, the controllers, the multi-rate
# loop and the aero numerics of quadrotor_hover_step.yaml (see there).
#
# Speed schedule (north): hover until 0.35 s, 0 -> 2.5 m/s over 0.5 s, held until 2.35 s,
# 2.5 -> 5 m/s over 0.5 s, held until 4.35 s (1.5 s plateaus: with 0.8-1.0 s plateaus the
# trims were not steady, the position loop still making up its lag). The position set point
# x_sp is its exact integral (a table every 0.05 s, linear between), the speed itself enters
# quad_position as the velocity feed-forward vx_ff, so the velocity loop flies the speed and the
# position loop only trims the lag. Altitude and the east position are held at the start
# point's.
#
# The ramps' acceleration enters as ax_ff (the position does not fall behind), and the attitude
# loop's integral carries the rotors' nose-up moment in forward flight (see the att block).
#
# Measured on these defaults (2026-12-18, 2670 s wall, two numba threads, the 2 cores shared
# with another run for most of it): altitude within 7 cm; trim1 2.52 m/s at -0.7 deg, 103.5 W;
# trim2 5.06 m/s at -3.0 deg, 97.7 W; hover 91.8 W (docs/multirotor.md "Status"). With the
# hover gains (int_max 5) the pitch lagged its set point by 10-20 deg at speed and the 5 m/s
# plateau swung +-15-18 deg.
#
# Figures (summary.json, the multirotor monitor's trim windows, each the last 0.5 s of a
# plateau): trim<k>_speed_mps, trim<k>_pitch_deg (the trim pitch, nose down negative),
# trim<k>_power_W (the four rotors' shaft power), trim<k>_altitude_change_m; k = 0 hover,
# 1 at 2.5 m/s, 2 at 5 m/s; hover_rpm vs hover_rpm_isolated as in hover_step.
case: quadrotor_forward
description: quadrotor accelerating to 5 m/s and holding altitude (FMU controllers, JSBSim, VPM rotor wakes)
run: {name: quadrotor_forward, dt: 5.0e-4, t_end: 4.35}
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
      parameters: {mass: 1.2, kp_z: 16.0, ki_z: 4.0, kd_z: 7.2, kp_xy: 2.0, v_xy_max: 7.0,
                   kp_vxy: 5.0, ki_vxy: 1.0, tilt_max: 0.5236, thrust_min: 2.0,
                   thrust_max: 24.0}
      inputs:
        x_sp: {function: {type: table,
                      t: [0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6,
                        0.65, 0.7, 0.75, 0.8, 0.85, 0.9, 0.95, 1, 1.05, 1.1, 1.15, 1.2, 1.25,
                        1.3, 1.35, 1.4, 1.45, 1.5, 1.55, 1.6, 1.65, 1.7, 1.75, 1.8, 1.85, 1.9,
                        1.95, 2, 2.05, 2.1, 2.15, 2.2, 2.25, 2.3, 2.35, 2.4, 2.45, 2.5, 2.55,
                        2.6, 2.65, 2.7, 2.75, 2.8, 2.85, 2.9, 2.95, 3, 3.05, 3.1, 3.15, 3.2,
                        3.25, 3.3, 3.35, 3.4, 3.45, 3.5, 3.55, 3.6, 3.65, 3.7, 3.75, 3.8, 3.85,
                        3.9, 3.95, 4, 4.05, 4.1, 4.15, 4.2, 4.25, 4.3, 4.35],
                      values: [0, 0, 0, 0, 0, 0, 0, 0, 0.00625, 0.025, 0.05625, 0.1, 0.15625, 0.225,
                        0.30625, 0.4, 0.50625, 0.625, 0.75, 0.875, 1, 1.125, 1.25, 1.375, 1.5,
                        1.625, 1.75, 1.875, 2, 2.125, 2.25, 2.375, 2.5, 2.625, 2.75, 2.875, 3,
                        3.125, 3.25, 3.375, 3.5, 3.625, 3.75, 3.875, 4, 4.125, 4.25, 4.375,
                        4.50625, 4.65, 4.80625, 4.975, 5.15625, 5.35, 5.55625, 5.775, 6.00625,
                        6.25, 6.5, 6.75, 7, 7.25, 7.5, 7.75, 8, 8.25, 8.5, 8.75, 9, 9.25, 9.5,
                        9.75, 10, 10.25, 10.5, 10.75, 11, 11.25, 11.5, 11.75, 12, 12.25, 12.5,
                        12.75, 13, 13.25, 13.5, 13.75]},
               signal: ctrl/x_sp, unit: m}
        vx_ff: {function: {type: table, t: [0, 0.35, 0.85, 2.35, 2.85],
                           values: [0, 0, 2.5, 2.5, 5.0]}, signal: ctrl/vx_ff, unit: m/s}
        # the speed ramps' own acceleration (5 m/s^2; each edge one step of run.dt wide)
        ax_ff: {function: {type: table, t: [0, 0.35, 0.3505, 0.85, 0.8505, 2.35, 2.3505, 2.85,
                                            2.8505],
                           values: [0, 0, 5.0, 5.0, 0, 0, 5.0, 5.0, 0]},
                signal: ctrl/ax_ff, unit: m/s2}
        y_sp: {function: 0.0, signal: ctrl/y_sp, unit: m}
        z_sp: {function: 0.0, signal: ctrl/z_sp, unit: m}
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
      # Roll and pitch: the PID's poles at (s + a)(s^2 + 2 zeta omega_n s + omega_n^2) with
      # omega_n 18 rad/s, zeta 0.7, a 3 1/s: kp = omega_n^2 + 2 zeta omega_n a, ki = a omega_n^2,
      # kd = 2 zeta omega_n + a. In forward flight the front rotors gain thrust and the rear ones
      # lose it (CT 0.086 / 0.063 at 2.6 m/s against 0.072 in hover), a nose-up moment of
      # 0.2-0.25 N m per m/s that the integral carries: int_max 150 rad/s^2 (1.9 N m), torque limit
      # 2 N m (about what the rotors give between rpm_min and rpm_max at hover thrust).
      parameters: {Ixx: 0.01248, Iyy: 0.01248, Izz: 0.02382, kp_roll: 400.0, ki_roll: 972.0,
                   kd_roll: 28.2, kp_pitch: 400.0, ki_pitch: 972.0, kd_pitch: 28.2,
                   int_max: 150.0, tau_max_x: 2.0, tau_max_y: 2.0}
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
      trim: [{t0: 0.15, t1: 0.35}, {t0: 1.85, t1: 2.35}, {t0: 3.85, t1: 4.35}]
  vtk: {use: vtk, config: {every: 400}}     # particles and blades for ParaView every 0.2 s
