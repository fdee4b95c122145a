# expect: isolate_observer_and_thread.yaml: plugins.log.isolate: isolate: process is for participants; 'mcap' is an observer
# expect: isolate_observer_and_thread.yaml: plugins.fdm.isolate: must be one of 'none', 'process' (got 'thread')
run: {name: bad, dt: 0.001, steps: 5}
plugins:
  log: {use: mcap, isolate: process}
  fdm:
    use: jsbsim
    isolate: thread
    config: {earth: flat, mass: {mass: 1.0, principal: [0.05, 0.08, 0.10]}, initial: {altitude: 1000.0}}
