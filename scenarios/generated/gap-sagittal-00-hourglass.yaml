format: vimiqp.scenario/1
name: gap-sagittal-00-hourglass
description: >
  Generated (issue #17), class gap-sagittal:
  hourglass w=0.269 h=0.488 waist=0.127 (m). Facts: clearance_m 0.033, gap_m 0.302, stand_height_m 0.488, pass_turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.1345, 0.244], [-0.1345, 0.244], [-0.0635, 0], [-0.1345, -0.244], [0.1345, -0.244], [0.0635, 0]]
  mass: 0.1
environment:
  boundary: [[0.973, 0], [0.973, 0.799], [0.23, 0.799], [0, 0.57], [-0.23, 0.799], [-0.973, 0.799], [-0.973, 0], [-0.23, 0], [0, 0.268], [0.23, 0]]
  obstacles: []
start: [-0.558615, 0.244, 0]
goal: [0.558615, 0.244, 0]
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
