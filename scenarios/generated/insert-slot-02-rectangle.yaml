format: vimiqp.scenario/1
name: insert-slot-02-rectangle
description: >
  Generated (issue #17), class insert-slot:
  rectangle w=0.202 h=0.411 (m). Facts: clearance_m 0.007, slot_m 0.209, sill_m 0.265, inserted_fraction 0.815, turn_deg 90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.101, 0.2055], [-0.101, 0.2055], [-0.101, -0.2055], [0.101, -0.2055]]
  mass: 0.1
environment:
  boundary: [[-0.693, 0], [0, 0], [0, 0.265], [0.461, 0.265], [0.461, 0.474], [0, 0.474], [0, 0.74], [-0.693, 0.74]]
  obstacles: []
start: [-0.341, 0.2055, 0]
goal: [0.129465, 0.366, 90]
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
