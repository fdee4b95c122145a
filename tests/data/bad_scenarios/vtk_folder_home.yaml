# expect: vtk_folder_home.yaml: plugins.vtk.config.folder: must be a path inside the run folder, not an absolute path (got '~'): it is relative to runs/<name>-<UTC stamp>/
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  vtk: {use: vtk, config: {folder: '~'}}
