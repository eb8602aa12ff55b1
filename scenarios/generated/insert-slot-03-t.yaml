format: vimiqp.scenario/1
name: insert-slot-03-t
description: >
  Generated (issue #17), class insert-slot:
  T bar=0.416 bar_t=0.141 stem_w=0.138 stem_h=0.386 (m). Facts: clearance_m 0.02, slot_m 0.547, sill_m 0.41, inserted_fraction 0.821, turn_deg 0.
  Written by python -m vimiqp.suite.generate --seed 0; edit the generator,
  not this file.
plane: sagittal
object:
  vertices: [[-0.208, -0.1959076], [0.208, -0.1959076], [0.208, -0.0549076], [0.069, -0.0549076], [0.069, 0.3310924], [-0.069, 0.3310924], [-0.069, -0.0549076], [-0.208, -0.0549076]]
  mass: 0.1
environment:
  boundary: [[-0.776, 0], [0, 0], [0, 0.41], [0.499, 0.41], [0.499, 0.957], [0, 0.957], [0, 1.11], [-0.776, 1.11]]
  obstacles: []
start: [-0.354, 0.195908, 0]
goal: [0.133536, 0.605908, 0]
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
