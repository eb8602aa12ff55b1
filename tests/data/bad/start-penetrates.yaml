# the start pose sinks 5 cm into the floor
name: tiny
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
start: [0, 0.05, 0]
goal: [0.5, 0.1, 0]
