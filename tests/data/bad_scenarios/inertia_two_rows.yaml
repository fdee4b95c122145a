# expect: inertia_two_rows.yaml: plugins.fdm.config.mass.inertia_B: expected a list of 3 lists of 3 numbers (got 2: [[1, 0, 0], [0, 1, 0]])
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    config:
      earth: flat
      mass: {mass: 1.0, inertia_B: [[1, 0, 0], [0, 1, 0]]}
      initial: {altitude: 1000.0}
