format: vimiqp.scenario/1
name: gap-traversal-03-hourglass
description: >
  Generated (issue #17), class gap-traversal:
  hourglass w=0.222 h=0.492 waist=0.153 (m). Facts: clearance_m 0.025, gap_m 0.247, stand_height_m 0.492, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[0.111, 0.246], [-0.111, 0.246], [-0.0765, 0], [-0.111, -0.246], [0.111, -0.246], [0.0765, 0]]
  mass: 0.1
environment:
  boundary: [[0.934, 0], [0.934, 0.72], [0.256, 0.72], [0, 0.489], [-0.256, 0.72], [-0.934, 0.72], [-0.934, 0], [-0.256, 0], [0, 0.242], [0.256, 0]]
  obstacles: []
start: [-0.575883, 0.36, 0]
goal: [0.575883, 0.36, 0]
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
