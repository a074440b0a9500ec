# The paper's simulated environment (Shade & Newman, ICRA 2011, section VII-A): "a 100 m^3
# bounding box with internal horizontal and vertical walls", voxels of 20 x 20 x 20 cm. A
# closed box of 23^3 cells at 0.2 m (4.6 m a side, 97 m^3) in two levels 2 m tall, joined by
# a 1.2 x 1.2 m opening in the floor between them; on each level a wall with a 1.2 m wide
# doorway. The camera starts in a corner of the lower level. Every face lies on the 0.2 m
# grid; every opening is 6 cells wide. The paper's grid size (51^3 cells) fits this volume
# at no voxel size of 20 cm: paper_room_51 is that reading. On this one the frontier
# baseline takes the paper's own 130 scans and 62 m; see README, "Reproducing Table I".
name: paper_room
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [4.6, 4.6, 4.6]}
solids:
  - box: {min: [0, 0, 0], max: [4.6, 4.6, 0.2]}  # floor
  - box: {min: [0, 0, 4.4], max: [4.6, 4.6, 4.6]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 4.6, 4.4]}  # wall x-
  - box: {min: [4.4, 0, 0.2], max: [4.6, 4.6, 4.4]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [4.4, 0.2, 4.4]}  # wall y-
  - box: {min: [0.2, 4.4, 0.2], max: [4.4, 4.6, 4.4]}  # wall y+
  # the floor between the levels, z 2.2-2.4, with an opening at x, y in [3.0, 4.2]
  - box: {min: [0.2, 0.2, 2.2], max: [4.4, 3.0, 2.4]}
  - box: {min: [0.2, 3.0, 2.2], max: [3.0, 4.4, 2.4]}
  - box: {min: [3.0, 4.2, 2.2], max: [4.4, 4.4, 2.4]}
  - box: {min: [4.2, 3.0, 2.2], max: [4.4, 4.2, 2.4]}
  # lower level: a wall at x 2.2-2.4 with a doorway at y 0.8-2.0, z up to 1.8
  - box: {min: [2.2, 0.2, 0.2], max: [2.4, 0.8, 2.2]}
  - box: {min: [2.2, 2.0, 0.2], max: [2.4, 4.4, 2.2]}
  - box: {min: [2.2, 0.8, 1.8], max: [2.4, 2.0, 2.2]}  # lintel
  # upper level: a wall at y 2.2-2.4 with a doorway at x 0.8-2.0, z up to 4.0
  - box: {min: [0.2, 2.2, 2.4], max: [0.8, 2.4, 4.4]}
  - box: {min: [2.0, 2.2, 2.4], max: [4.4, 2.4, 4.4]}
  - box: {min: [0.8, 2.2, 4.0], max: [2.0, 2.4, 4.4]}  # lintel
start: {position: [0.9, 0.9, 1.1], yaw_deg: 45, pitch_deg: 0}
camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 5.0, depth_noise: 0.0}
scan_spacing_m: 0.5
mode: 3d
