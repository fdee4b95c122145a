# expect: nonfinite_maybe.yaml: plugins.fdm.nonfinite: must be one of 'warn', 'fail' (got 'maybe')
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    nonfinite: maybe
    config: {earth: flat, mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}, initial: {altitude: 1000.0}}
