format: vimiqp.scenario/1
name: lift-step-04-square
description: >
  Generated (issue #17), class lift-step:
  square side=0.27 (m). Facts: step_m 0.254, turn_deg 90, headroom_m 0.485.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.135, 0.135], [-0.135, 0.135], [-0.135, -0.135], [0.135, -0.135]]
  mass: 0.1
environment:
  boundary: [[-0.774, 0], [0, 0], [0, 0.254], [0.512, 0.254], [0.512, 0.739], [-0.774, 0.739]]
  obstacles: []
start: [-0.412, 0.135, 0]
goal: [0.23, 0.389, 90]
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
