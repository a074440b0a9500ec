# A maze of long winding corridors: a perfect maze (recursive backtracker, seed 4) of 8 x 8
# cells, corridors 1.0 m wide (5 cells) between 0.2 m walls, 2.4 m floor to ceiling.
name: maze
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [9.8, 9.8, 2.8]}
solids:
  - box: {min: [0, 0, 0], max: [9.8, 9.8, 0.2]}  # floor
  - box: {min: [0, 0, 2.6], max: [9.8, 9.8, 2.8]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 9.8, 2.6]}  # wall x-
  - box: {min: [9.6, 0, 0.2], max: [9.8, 9.8, 2.6]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [9.6, 0.2, 2.6]}  # wall y-
  - box: {min: [0.2, 9.6, 0.2], max: [9.6, 9.8, 2.6]}  # wall y+
  # walls along x (between rows j and j+1), merged into runs
  - box: {min: [0, 1.2, 0.2], max: [1.4, 1.4, 2.6]}
  - box: {min: [4.8, 1.2, 0.2], max: [8.6, 1.4, 2.6]}
  - box: {min: [1.2, 2.4, 0.2], max: [8.6, 2.6, 2.6]}
  - box: {min: [1.2, 3.6, 0.2], max: [5, 3.8, 2.6]}
  - box: {min: [6, 3.6, 0.2], max: [8.6, 3.8, 2.6]}
  - box: {min: [2.4, 4.8, 0.2], max: [5, 5, 2.6]}
  - box: {min: [7.2, 4.8, 0.2], max: [9.8, 5, 2.6]}
  - box: {min: [1.2, 6, 0.2], max: [2.6, 6.2, 2.6]}
  - box: {min: [3.6, 6, 0.2], max: [5, 6.2, 2.6]}
  - box: {min: [6, 6, 0.2], max: [8.6, 6.2, 2.6]}
  - box: {min: [2.4, 7.2, 0.2], max: [3.8, 7.4, 2.6]}
  - box: {min: [4.8, 7.2, 0.2], max: [8.6, 7.4, 2.6]}
  - box: {min: [3.6, 8.4, 0.2], max: [5, 8.6, 2.6]}
  - box: {min: [7.2, 8.4, 0.2], max: [9.8, 8.6, 2.6]}
  # walls along y (between columns i and i+1), merged into runs
  - box: {min: [1.2, 1.2, 0.2], max: [1.4, 2.6, 2.6]}
  - box: {min: [1.2, 3.6, 0.2], max: [1.4, 8.6, 2.6]}
  - box: {min: [2.4, 0, 0.2], max: [2.6, 1.4, 2.6]}
  - box: {min: [2.4, 6, 0.2], max: [2.6, 7.4, 2.6]}
  - box: {min: [2.4, 8.4, 0.2], max: [2.6, 9.8, 2.6]}
  - box: {min: [3.6, 1.2, 0.2], max: [3.8, 2.6, 2.6]}
  - box: {min: [3.6, 4.8, 0.2], max: [3.8, 6.2, 2.6]}
  - box: {min: [3.6, 7.2, 0.2], max: [3.8, 8.6, 2.6]}
  - box: {min: [4.8, 0, 0.2], max: [5, 1.4, 2.6]}
  - box: {min: [4.8, 6, 0.2], max: [5, 7.4, 2.6]}
  - box: {min: [4.8, 8.4, 0.2], max: [5, 9.8, 2.6]}
  - box: {min: [6, 3.6, 0.2], max: [6.2, 6.2, 2.6]}
  - box: {min: [6, 7.2, 0.2], max: [6.2, 8.6, 2.6]}
  - box: {min: [8.4, 2.4, 0.2], max: [8.6, 3.8, 2.6]}
  - box: {min: [8.4, 6, 0.2], max: [8.6, 7.4, 2.6]}
start: {position: [0.7, 0.7, 1.3], yaw_deg: 0, pitch_deg: 0}
