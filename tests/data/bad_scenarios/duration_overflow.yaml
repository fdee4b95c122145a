# expect: duration_overflow.yaml: run: 1e+17 steps of 1 s last longer than the bus's time range (9.22e+09 s: int64 ns, about 292 years)
run: {name: bad, dt: 1.0, steps: 100000000000000000}
