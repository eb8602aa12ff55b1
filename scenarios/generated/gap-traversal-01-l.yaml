format: vimiqp.scenario/1
name: gap-traversal-01-l
description: >
  Generated (issue #17), class gap-traversal:
  L w=0.288 h=0.424 t=0.086 (m). Facts: clearance_m 0.022, gap_m 0.31, stand_height_m 0.424, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[-0.0894665, -0.1574665], [0.1985335, -0.1574665], [0.1985335, -0.0714665], [-0.0034665, -0.0714665], [-0.0034665, 0.2665335], [-0.0894665, 0.2665335]]
  mass: 0.1
environment:
  boundary: [[0.931, 0], [0.931, 0.921], [0.243, 0.921], [0, 0.557], [-0.243, 0.921], [-0.931, 0.921], [-0.931, 0], [-0.243, 0], [0, 0.247], [0.243, 0]]
  obstacles: []
start: [-0.574148, 0.4605, 0]
goal: [0.574148, 0.4605, 0]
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
