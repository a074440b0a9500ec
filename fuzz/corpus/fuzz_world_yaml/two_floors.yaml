# Two floors (2.8 m inside each) joined only by a 2.2 x 2.2 m stair shaft through the floor
# between them, in the north-east corner: reaching the upper floor needs full 6-DOF motion.
# The ground floor is split by a wall with a door; the upper floor by two.
name: two_floors
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [12.2, 8.2, 6.2]}
solids:
  - box: {min: [0, 0, 0], max: [12.2, 8.2, 0.2]}  # floor
  - box: {min: [0, 0, 6], max: [12.2, 8.2, 6.2]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 8.2, 6]}  # wall x-
  - box: {min: [12, 0, 0.2], max: [12.2, 8.2, 6]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [12, 0.2, 6]}  # wall y-
  - box: {min: [0.2, 8, 0.2], max: [12, 8.2, 6]}  # wall y+
  # the floor between the levels, z 3.0-3.2, with the shaft at x 9.8-12.0, y 5.8-8.0
  - box: {min: [0.2, 0.2, 3], max: [12, 5.8, 3.2]}
  - box: {min: [0.2, 5.8, 3], max: [9.8, 8, 3.2]}
  # ground floor: a wall at x 6.0-6.2 with a door at y 1.0-2.2
  - box: {min: [6, 0.2, 0.2], max: [6.2, 1, 3]}
  - box: {min: [6, 2.2, 0.2], max: [6.2, 8, 3]}
  - box: {min: [6, 1, 2.4], max: [6.2, 2.2, 3]}  # lintel
  # upper floor: a wall at y 4.0-4.2 with a door at x 2.0-3.2
  - box: {min: [0.2, 4, 3.2], max: [2, 4.2, 6]}
  - box: {min: [3.2, 4, 3.2], max: [12, 4.2, 6]}
  - box: {min: [2, 4, 5.4], max: [3.2, 4.2, 6]}  # lintel
  # upper floor: a wall at x 4.0-4.2 north of it with a door at y 6.0-7.0
  - box: {min: [4, 4.2, 3.2], max: [4.2, 6, 6]}
  - box: {min: [4, 7, 3.2], max: [4.2, 8, 6]}
  - box: {min: [4, 6, 5.4], max: [4.2, 7, 6]}  # lintel
start: {position: [1.1, 1.1, 1.3], yaw_deg: 30, pitch_deg: 0}
