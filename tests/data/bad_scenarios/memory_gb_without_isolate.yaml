# expect: memory_gb_without_isolate.yaml: plugins.fdm: memory_gb limits the child process of isolate: process; give isolate: process too
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {enabled: false}
  fdm:
    use: jsbsim
    memory_gb: 2
    config: {earth: flat, mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}, initial: {altitude: 1000.0}}
