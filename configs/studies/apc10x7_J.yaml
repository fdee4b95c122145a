# APC Thin-Electric 10x7 propeller at 9200 RPM in axial flow: CT, CQ and eta against the
# advance ratio J = V/(n D), 0.1 ... 0.7 (FLOWUnsteady's propeller J sweep covers 0.1-0.775).
# The packaged apc10x7_advance scenario (4 revolutions, figures the mean of the last 2) with
# engine.state.advance_ratio swept. No measured data is packaged for this propeller, so no
# reference is drawn (McCrink & Gregory 2017 is the reference to compare by hand).
# Run: vortexhub sweep studies/apc10x7_J.yaml   -> studies/apc10x7_J/
name: apc10x7_J
description: APC 10x7E propeller, CT, CQ and eta vs advance ratio at 9200 RPM
scenario: apc10x7_advance
design: grid
parameters:
  J: {key: engine.state.advance_ratio, range: {start: 0.1, stop: 0.7, step: 0.1}}
figures: [CT, CQ, eta]
