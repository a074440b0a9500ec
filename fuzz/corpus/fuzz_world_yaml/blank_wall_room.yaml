# tiny_room with a blank (texture: none) far wall: stereo gets no depth from it, so the
# frontier before it can never be cleared and stereo exploration must end saying so.
name: blank_wall_room
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [4.4, 3.4, 2.4]}
solids:
  - box: {min: [0, 0, 0], max: [4.4, 3.4, 0.2]}     # floor
  - box: {min: [0, 0, 2.2], max: [4.4, 3.4, 2.4]}   # ceiling
  - box: {min: [0, 0, 0], max: [0.2, 3.4, 2.4]}
  - box: {min: [4.2, 0, 0], max: [4.4, 3.4, 2.4], texture: none}  # the blank wall
  - box: {min: [0, 0, 0], max: [4.4, 0.2, 2.4]}
  - box: {min: [0, 3.2, 0], max: [4.4, 3.4, 2.4]}
  - box: {min: [2.0, 0, 0], max: [2.2, 1.8, 2.4]}   # partition, doorway y in [1.8, 2.6]
  - box: {min: [2.0, 2.6, 0], max: [2.2, 3.4, 2.4]}
start: {position: [1.0, 1.0, 1.1], yaw_deg: 0, pitch_deg: 0}
camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 4.0, stereo_width: 256, stereo_height: 192}
scan_spacing_m: 0.5
