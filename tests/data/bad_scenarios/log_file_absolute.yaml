# expect: log_file_absolute.yaml: plugins.log.config.file: must be a path inside the run folder, not an absolute path (got '/tmp/victim.txt'): it is relative to runs/<name>-<UTC stamp>/
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {config: {file: /tmp/victim.txt}}
