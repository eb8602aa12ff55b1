format: vimiqp.scenario/1
name: pivot-corner-00-l
description: >
  Generated (issue #17), class pivot-corner:
  L w=0.313 h=0.515 t=0.126 (m). Facts: turn_deg 90, pivot_reach_m 0.602656, ceiling_m 0.839.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.2056887, -0.1046887], [0.2056887, 0.2083113], [0.0796887, 0.2083113], [0.0796887, 0.0213113], [-0.3093113, 0.0213113], [-0.3093113, -0.1046887]]
  mass: 0.1
environment:
  boundary: [[-1.072, 0], [0.605, 0], [0.605, 0.839], [-1.072, 0.839]]
  obstacles: []
start: [0.075811, 0.104689, 0]
goal: [-0.338189, 0.309312, 90]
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
