# The paper's simulated environment read from its grid size (Shade & Newman, ICRA 2011,
# section VII-A: "an occupancy grid with 132651 (51^3) elements", voxels of 20 cm): a closed
# box of 51^3 cells at 0.2 m (10.2 m a side, 1061 m^3, ten times the paper's "100 m^3
# bounding box") with internal horizontal and vertical walls. paper_room is the other
# reading, the one the paper's results agree with; see README, "Reproducing Table I". Two
# levels 4.8 m tall, joined by a 2 x 2 m opening in the floor between them; on each level a
# wall with a 1.2 x 2.4 m doorway. The camera starts in a corner of the lower level.
# Every face lies on the 0.2 m grid; every opening is at least 6 cells wide.
name: paper_room_51
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [10.2, 10.2, 10.2]}
solids:
  - box: {min: [0, 0, 0], max: [10.2, 10.2, 0.2]}  # floor
  - box: {min: [0, 0, 10], max: [10.2, 10.2, 10.2]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 10.2, 10]}  # wall x-
  - box: {min: [10, 0, 0.2], max: [10.2, 10.2, 10]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [10, 0.2, 10]}  # wall y-
  - box: {min: [0.2, 10, 0.2], max: [10, 10.2, 10]}  # wall y+
  # the floor between the levels, z 5.0-5.2, with an opening at x, y in [6.8, 8.8]
  - box: {min: [0.2, 0.2, 5], max: [10, 6.8, 5.2]}
  - box: {min: [0.2, 6.8, 5], max: [6.8, 10, 5.2]}
  - box: {min: [8.8, 6.8, 5], max: [10, 10, 5.2]}
  - box: {min: [6.8, 8.8, 5], max: [8.8, 10, 5.2]}
  # lower level: a wall at x 5.0-5.2 with a doorway at y 2.0-3.2, z up to 2.6
  - box: {min: [5, 0.2, 0.2], max: [5.2, 2, 5]}
  - box: {min: [5, 3.2, 0.2], max: [5.2, 10, 5]}
  - box: {min: [5, 2, 2.6], max: [5.2, 3.2, 5]}  # lintel
  # upper level: a wall at y 5.0-5.2 with a doorway at x 3.0-4.2, z up to 7.6
  - box: {min: [0.2, 5, 5.2], max: [3, 5.2, 10]}
  - box: {min: [4.2, 5, 5.2], max: [10, 5.2, 10]}
  - box: {min: [3, 5, 7.6], max: [4.2, 5.2, 10]}  # lintel
start: {position: [1.1, 1.1, 1.1], yaw_deg: 45, pitch_deg: 0}
camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 5.0, depth_noise: 0.0}
scan_spacing_m: 0.5
mode: 3d
