# expect: dt_1e300.yaml: run.dt: must be at most 9.22e+09 s, the bus's time range (int64 ns, about 292 years; got 1e+300)
run: {name: bad, dt: 1e300, steps: 5}
