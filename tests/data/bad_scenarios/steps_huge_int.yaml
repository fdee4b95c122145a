# expect: steps_huge_int.yaml: run.steps: must be at most 9.22e+18, the bus's time range in 1 ns ticks (int64 ns, about 292 years; got 1e+23)
run: {name: bad, dt: 0.01, steps: 100000000000000000000000}
