# expect: case_as_name_long.yaml: case: is the run folder stem when run.name is not given, and it must be at most 100 characters, the stem of the run folder (got 150) (or give run.name)
case: cccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccccc
run: {dt: 0.01, steps: 5}
