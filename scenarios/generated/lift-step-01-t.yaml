format: vimiqp.scenario/1
name: lift-step-01-t
description: >
  Generated (issue #17), class lift-step:
  T bar=0.532 bar_t=0.118 stem_w=0.158 stem_h=0.272 (m). Facts: step_m 0.26, turn_deg 0, headroom_m 0.886.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.2646163, -0.1408754], [-0.036777, 0.2975149], [-0.1340139, 0.2306645], [-0.028073, 0.0765687], [-0.2522125, -0.0775272], [-0.1627009, -0.2077258], [0.0614385, -0.0536299], [0.1673794, -0.2077258]]
  mass: 0.1
environment:
  boundary: [[-0.945, 0], [0, 0], [0, 0.26], [0.854, 0.26], [0.854, 1.146], [-0.945, 1.146]]
  obstacles: []
start: [-0.444616, 0.207726, 0]
goal: [0.306212, 0.467726, 0]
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
