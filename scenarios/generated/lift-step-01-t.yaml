format: vimiqp.scenario/1
name: lift-step-01-t
description: >
  Generated (issue #17), class lift-step:
  T bar=0.532 bar_t=0.118 stem_w=0.158 stem_h=0.272 (m). Facts: step_m 0.26, turn_deg 0, headroom_m 0.886.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.2646, -0.1409], [-0.0368, 0.2975], [-0.1341, 0.2306], [-0.0281, 0.0765], [-0.2522, -0.0776], [-0.1627, -0.2078], [0.0614, -0.0537], [0.1673, -0.2078]]
  mass: 0.1
environment:
  boundary: [[-0.945, 0], [0, 0], [0, 0.26], [0.854, 0.26], [0.854, 1.146], [-0.945, 1.146]]
  obstacles: []
start: [-0.4446, 0.2078, 0]
goal: [0.3062, 0.4678, 0]
friction:
  finger: 0.1
  environment: 0.1
fingers:
  count: 2
planner:
  slices: 7
  slice_range: [-90, 90]
  dt: 0.1
  mccormick_segments: 12
  time_limit: 60
