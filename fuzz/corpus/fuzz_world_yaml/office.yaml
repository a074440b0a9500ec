# One floor of an office: a corridor (1.8 m wide) along x with four rooms to the south and
# three to the north, doors 1.0 m wide and 2.2 m tall, walls floor to ceiling (2.8 m
# inside), two cabinets flush in room corners. Meant for the 2D mode: the plane through the
# start at 1.3 m cuts every wall and door.
name: office
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [20.2, 12.2, 3.2]}
solids:
  - box: {min: [0, 0, 0], max: [20.2, 12.2, 0.2]}  # floor
  - box: {min: [0, 0, 3], max: [20.2, 12.2, 3.2]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 12.2, 3]}  # wall x-
  - box: {min: [20, 0, 0.2], max: [20.2, 12.2, 3]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [20, 0.2, 3]}  # wall y-
  - box: {min: [0.2, 12, 0.2], max: [20, 12.2, 3]}  # wall y+
  # south corridor wall, y 5.0-5.2, four doors
  - box: {min: [0.2, 5, 0.2], max: [2, 5.2, 3]}
  - box: {min: [3, 5, 0.2], max: [7, 5.2, 3]}
  - box: {min: [8, 5, 0.2], max: [12, 5.2, 3]}
  - box: {min: [13, 5, 0.2], max: [17, 5.2, 3]}
  - box: {min: [18, 5, 0.2], max: [20, 5.2, 3]}
  - box: {min: [2, 5, 2.4], max: [3, 5.2, 3]}  # lintel
  - box: {min: [7, 5, 2.4], max: [8, 5.2, 3]}  # lintel
  - box: {min: [12, 5, 2.4], max: [13, 5.2, 3]}  # lintel
  - box: {min: [17, 5, 2.4], max: [18, 5.2, 3]}  # lintel
  # north corridor wall, y 7.0-7.2, three doors
  - box: {min: [0.2, 7, 0.2], max: [3, 7.2, 3]}
  - box: {min: [4, 7, 0.2], max: [9.6, 7.2, 3]}
  - box: {min: [10.6, 7, 0.2], max: [16.4, 7.2, 3]}
  - box: {min: [17.4, 7, 0.2], max: [20, 7.2, 3]}
  - box: {min: [3, 7, 2.4], max: [4, 7.2, 3]}  # lintel
  - box: {min: [9.6, 7, 2.4], max: [10.6, 7.2, 3]}  # lintel
  - box: {min: [16.4, 7, 2.4], max: [17.4, 7.2, 3]}  # lintel
  # partitions between the south rooms
  - box: {min: [5, 0.2, 0.2], max: [5.2, 5, 3]}
  - box: {min: [10, 0.2, 0.2], max: [10.2, 5, 3]}
  - box: {min: [15, 0.2, 0.2], max: [15.2, 5, 3]}
  # partitions between the north rooms
  - box: {min: [6.6, 7.2, 0.2], max: [6.8, 12, 3]}
  - box: {min: [13.4, 7.2, 0.2], max: [13.6, 12, 3]}
  # cabinets flush in room corners
  - box: {min: [5.2, 0.2, 0.2], max: [6, 1.4, 3]}
  - box: {min: [18.8, 11, 0.2], max: [20, 12, 3]}
start: {position: [1.1, 6.1, 1.3], yaw_deg: 0, pitch_deg: 0}
camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 5.0, depth_noise: 0.0}
scan_spacing_m: 0.5
mode: 2d
