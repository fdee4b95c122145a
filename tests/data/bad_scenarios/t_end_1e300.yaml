# expect: t_end_1e300.yaml: run.t_end: must be at most 9.22e+09 s, the bus's time range (int64 ns, about 292 years; got 1e+300)
run: {name: bad, dt: 0.01, t_end: 1e300}
