# expect: fmu_nan_and_unknown_names.yaml: plugins.ctrl.config.parameters.kp: expected true or false or a finite number or a list (got nan)
# expect: fmu_nan_and_unknown_names.yaml: plugins.ctrl.config.inputs.bogus: the FMU has no input 'bogus'; its inputs: setpoint, measurement, enable
# expect: fmu_nan_and_unknown_names.yaml: plugins.ctrl.config.parameters.kq: the FMU has no parameter 'kq' (did you mean 'kp'?); its parameters: kp, ki, kd, u_min, u_max, u_start, fail_at_time, terminate_at_time
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  ctrl:
    use: fmu
    config:
      fmu: pid
      parameters: {kp: .nan, kq: 1.0}
      inputs: {bogus: ctrl/x}
