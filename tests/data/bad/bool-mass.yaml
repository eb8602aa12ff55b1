# a boolean is not a number
name: tiny
plane: sagittal
object:
  vertices: [[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]]
  mass: yes
environment:
  boundary: [[-1, 0], [1, 0], [1, 1], [-1, 1]]
start: [0, 0.1, 0]
goal: [0.5, 0.1, 0]
