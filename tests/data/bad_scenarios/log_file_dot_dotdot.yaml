# expect: log_file_dot_dotdot.yaml: plugins.log.config.file: must stay inside the run folder: '..' is not allowed (got './../x.mcap')
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {config: {file: ./../x.mcap}}
