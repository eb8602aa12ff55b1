format: vimiqp.scenario/1
name: gap-traversal-04-t
description: >
  Generated (issue #17), class gap-traversal:
  T bar=0.441 bar_t=0.125 stem_w=0.104 stem_h=0.385 (m). Facts: clearance_m 0.031881, gap_m 0.486, stand_height_m 0.51, pass_turn_deg 66.362816.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: traversal
object:
  vertices: [[0.2205, 0.1697894], [-0.2205, 0.1697894], [-0.2205, 0.0447894], [-0.052, 0.0447894], [-0.052, -0.3402106], [0.052, -0.3402106], [0.052, 0.0447894], [0.2205, 0.0447894]]
  mass: 0.1
environment:
  boundary: [[1.193, 0], [1.193, 1.085], [0.276, 1.085], [0, 0.826], [-0.276, 1.085], [-1.193, 1.085], [-1.193, 0], [-0.276, 0], [0, 0.34], [0.276, 0]]
  obstacles: []
start: [-0.670162, 0.5425, 0]
goal: [0.670162, 0.5425, 0]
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
