# expect: t_end_inf.yaml: run.t_end: expected a finite number (got inf)
run: {name: bad, dt: 0.01, t_end: .inf}
