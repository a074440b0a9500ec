# A small closed room with a partition wall and a doorway, for fast end-to-end tests.
name: tiny_room
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [4.4, 3.4, 2.4]}
solids:
  - box: {min: [0, 0, 0], max: [4.4, 3.4, 0.2]}     # floor
  - box: {min: [0, 0, 2.2], max: [4.4, 3.4, 2.4]}   # ceiling
  - box: {min: [0, 0, 0], max: [0.2, 3.4, 2.4]}
  - box: {min: [4.2, 0, 0], max: [4.4, 3.4, 2.4]}
  - box: {min: [0, 0, 0], max: [4.4, 0.2, 2.4]}
  - box: {min: [0, 3.2, 0], max: [4.4, 3.4, 2.4]}
  - box: {min: [2.0, 0, 0], max: [2.2, 1.8, 2.4]}   # partition, doorway y in [1.8, 2.6]
  - box: {min: [2.0, 2.6, 0], max: [2.2, 3.4, 2.4]}
start: {position: [1.0, 1.0, 1.1], yaw_deg: 0, pitch_deg: 0}
camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 4.0}
scan_spacing_m: 0.5
