# expect: case_as_name.yaml: case: is the run folder stem when run.name is not given, and it must be a plain folder name, not a path (got 'a/b'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere (or give run.name)
case: a/b
run: {dt: 0.01, steps: 5}
