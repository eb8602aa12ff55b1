format: vimiqp.scenario/1
name: insert-slot-00-hexagon
description: >
  Generated (issue #17), class insert-slot:
  hexagon r=0.123 (m). Facts: clearance_m 0.027958, slot_m 0.241, sill_m 0.432, inserted_fraction 0.65, turn_deg -59.999994.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.0615, -0.1065211], [0.123, 0], [0.0615, 0.1065211], [-0.0615, 0.1065211], [-0.123, 0], [-0.0615, -0.1065211]]
  mass: 0.1
environment:
  boundary: [[-0.732, 0], [0, 0], [0, 0.432], [0.292, 0.432], [0.292, 0.673], [0, 0.673], [0, 0.817], [-0.732, 0.817]]
  obstacles: []
start: [-0.354, 0.106522, 0]
goal: [0.0369, 0.538522, -59.999994]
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
