format: vimiqp.scenario/1
name: insert-slot-04-square
description: >
  Generated (issue #17), class insert-slot:
  square side=0.308 (m). Facts: clearance_m 0.013, slot_m 0.321, sill_m 0.342, inserted_fraction 0.778, turn_deg -90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.154, 0.154], [-0.154, 0.154], [-0.154, -0.154], [0.154, -0.154]]
  mass: 0.1
environment:
  boundary: [[-0.639, 0], [0, 0], [0, 0.342], [0.304, 0.342], [0.304, 0.663], [0, 0.663], [0, 0.785], [-0.639, 0.785]]
  obstacles: []
start: [-0.299, 0.154, 0]
goal: [0.085624, 0.496, -90]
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
