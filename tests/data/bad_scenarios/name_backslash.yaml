# expect: name_backslash.yaml: run.name: must be a plain folder name, not a path (got 'a\\\\b'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere
run: {name: 'a\\b', dt: 0.01, steps: 5}
