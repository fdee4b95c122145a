# expect: name_absolute.yaml: run.name: must be a plain folder name, not a path (got '/tmp/x'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere
run: {name: /tmp/x, dt: 0.01, steps: 5}
