# expect: principal_two.yaml: plugins.fdm.config.mass.principal: expected 3 numbers (got 2: [0.05, 0.08])
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: 1.0, principal: [0.05, 0.08]}
      initial: {altitude: 1000.0}
