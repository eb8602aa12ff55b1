# the goal lies beyond the boundary
name: tiny
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
start: [0, 0.1, 0]
goal: [3, 0.1, 0]
