format: vimiqp.scenario/1
name: insert-slot-01-l
description: >
  Generated (issue #17), class insert-slot:
  L w=0.292 h=0.473 t=0.1 (m). Facts: clearance_m 0.028, slot_m 0.501, sill_m 0.4, inserted_fraction 0.834, turn_deg -90.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[0.1826534, -0.0921534], [0.1826534, 0.1998466], [0.0826534, 0.1998466], [0.0826534, 0.0078466], [-0.2903466, 0.0078466], [-0.2903466, -0.0921534]]
  mass: 0.1
environment:
  boundary: [[-0.743, 0], [0, 0], [0, 0.4], [0.397, 0.4], [0.397, 0.901], [0, 0.901], [0, 1.077], [-0.743, 1.077]]
  obstacles: []
start: [-0.308653, 0.092154, 0]
goal: [0.0438, 0.582654, -90]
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
