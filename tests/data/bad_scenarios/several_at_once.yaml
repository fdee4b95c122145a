# expect: several_at_once.yaml: run.name: must be a plain folder name, not a path (got '../x'): the run folder is runs/<name>-<UTC stamp>/; give --out DIR to put it elsewhere
# expect: several_at_once.yaml: run.dt: expected a finite number (got nan)
# expect: several_at_once.yaml: plugins.log.config.file: must be a path inside the run folder, not an absolute path (got '/tmp/victim.txt'): it is relative to runs/<name>-<UTC stamp>/
# expect: several_at_once.yaml: plugins.x.use: cannot import 'this': use: takes an installed plugin name
# expect: several_at_once.yaml: plugins.vtk.config.folder: must stay inside the run folder: '..' is not allowed (got '../v')
run: {name: ../x, dt: .nan, steps: 5}
plugins:
  log: {config: {file: /tmp/victim.txt}}
  x: {use: 'this:s'}
  vtk: {use: vtk, config: {folder: ../v}}
