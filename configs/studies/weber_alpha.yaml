# Weber & Brebner 45 deg swept wing (AR 5, RAE 101, 49.7 m/s) at the five angles of their
# Table 4B: the packaged swept_wing scenario with the pitch angle swept, CL and CD against the
# experiment (pressure plotting: CD is induced + form drag, no skin friction).
# The same cases as `vortexhub validate weber`; here each is a task on dask.distributed.
# Run: vortexhub sweep studies/weber_alpha.yaml   -> studies/weber_alpha/
name: weber_alpha
description: Weber & Brebner swept wing, CL and CD vs alpha against Table 4B
scenario: swept_wing
design: grid
parameters:
  alpha_deg: {key: "engine.state.euler_deg[1]", values: [2.1, 4.2, 6.3, 8.4, 10.5]}
figures: [CL, CD]
reference:
  file: ../data/weber_table4_CL_CD.csv
  parameter: alpha_deg
  x: alpha_deg
  figures: {CL: CL, CD: CD}
  label: "Weber & Brebner (1958), Table 4B"
