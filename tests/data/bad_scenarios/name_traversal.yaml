# expect: name_traversal.yaml: run.name: must be a plain folder name, not a path (got '../../x'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere
run: {name: ../../x, dt: 0.01, steps: 5}
