# expect: name_dotdot.yaml: run.name: must be a plain folder name, not a path (got '..'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere
run: {name: '..', dt: 0.01, steps: 5}
