# expect: fmu_no_binary_for_this_platform.yaml: plugins.struct.config: fmu: smd_torsion_win64_only.fmu has no binary for this platform (
run: {name: bad, dt: 0.01, steps: 5}
plugins:
  log: {enabled: false}
  struct:
    use: fmu
    config:
      fmu: parts/smd_torsion_win64_only.fmu
      outputs: {x: {signal: struct/x, unit: rad}}
