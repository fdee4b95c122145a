# Pitch-attitude hold: the free-flying glider of glider_freeflight.yaml (aero engine + JSBSim)
# with its all-moving horizontal tail as the tilting system `elevator`, commanded by the PID FMU
# (shipped, built from C on first use) that holds the pitch attitude through a step of the set
# point from the trim attitude to 3 deg above it.
#
# Sign: a positive tail tilt turns its leading edge up, adds tail lift and pitches the glider
# nose down, so the command is the negated PID output (scale: -1).
# The controller is enabled at release (0.6 s); the set point steps at 1.2 s.
# Figures (summary.json): ctrl_rise_time_s (10-90 %), ctrl_overshoot_pct, ctrl_settling_time_s
# (2 %), ctrl_steady_state_error [rad] (set point - pitch at the end), ctrl_u_min/max (command).
# The run's MCAP has the set point (ctrl/pitch_target), the measurement (vehicle/euler[1]) and
# the command (vehicle/tilt/elevator).
case: glider_pitch_hold
description: PID FMU holding the glider's pitch attitude through a set-point step (engine + JSBSim)
run: {name: glider_pitch_hold, dt: 0.008, t_end: 5.0}
engine:
  # no rho: the engine takes JSBSim's atmo/rho (ISA at the glider's altitude)
  vehicle:
    include: vehicles/glider.yaml
    tilting:
      # all-moving tail, hinged at its quarter chord (LE at x = -0.80 m, chord 0.12 m)
      elevator: {surfaces: [htail], hinge_point_B: [-0.83, 0.0, -0.05], hinge_axis_B: [0, 1, 0]}
  wake: {p_per_step: 1, overlap: 2.0, max_length: 3.0}
  particles_every: 10           # [ticks] aero/particles: the MCAP logs each field
plugins:
  fdm:
    use: jsbsim
    config:
      earth: flat
      # mass properties: the mass: block of the engine's vehicle (resource vehicle/mass)
      initial: {altitude: 1000.0, airspeed: 14.09, alpha: 1.985deg, gamma: -2.802deg}  # glider_freeflight's trim
      release_time: 0.6                      # [s]
  ctrl:
    use: fmu
    config:
      fmu: pid
      fmi_version: 2
      # elevator [rad] per pitch error [rad]; ki [1/s], kd [s]; command limited to +-15 deg
      parameters: {kp: 1.5, ki: 5.0, kd: 0.12, u_min: -0.26, u_max: 0.26}
      inputs:
        # trim pitch = gamma + alpha = -0.817 deg
        setpoint: {function: {type: step, t_step: 1.2, before: -0.817deg, after: 2.183deg},
                   signal: ctrl/pitch_target, unit: rad}
        measurement: {signal: vehicle/euler, index: 1, unit: rad}
        enable: {function: {type: step, t_step: 0.6, before: 0, after: 1}}
      outputs:
        u: {signal: vehicle/tilt/elevator, unit: rad, scale: -1.0}
      step_response: {setpoint: setpoint, measurement: measurement}
      report: [u]
