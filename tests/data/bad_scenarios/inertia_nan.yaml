# expect: inertia_nan.yaml: plugins.fdm.config.mass.principal[1]: expected a finite number (got nan)
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: 1.0, principal: [0.05, .nan, 0.10]}
      initial: {altitude: 1000.0}
