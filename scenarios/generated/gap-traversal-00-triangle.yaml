format: vimiqp.scenario/1
name: gap-traversal-00-triangle
description: >
  Generated (issue #17), class gap-traversal:
  triangle a=0.238 b=0.397 (m). Facts: clearance_m 0.032, gap_m 0.27, stand_height_m 0.397, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.0793333, -0.1323333], [0.1586667, -0.1323333], [-0.0793333, 0.2646667]]
  mass: 0.1
environment:
  boundary: [[0.973, 0], [0.973, 0.793], [0.237, 0.793], [0, 0.53], [-0.237, 0.793], [-0.973, 0.793], [-0.973, 0], [-0.237, 0], [0, 0.26], [0.237, 0]]
  obstacles: []
start: [-0.563301, 0.3965, 0]
goal: [0.563301, 0.3965, 0]
friction:
  finger: 0.1
  environment: 0.1
  ground: 0.3
fingers:
  count: 2
planner:
  slices: 7
  slice_range: [-90, 90]
  dt: 0.1
  mccormick_segments: 12
  time_limit: 60
