# A hall of 14 x 10 x 3.8 m (inside) with fifteen 0.6 m square columns, floor to ceiling,
# in 5 x 3 rows; 1.6 m or more between columns and to the walls.
name: pillars
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [14.2, 10.2, 4.2]}
solids:
  - box: {min: [0, 0, 0], max: [14.2, 10.2, 0.2]}  # floor
  - box: {min: [0, 0, 4], max: [14.2, 10.2, 4.2]}  # ceiling
  - box: {min: [0, 0, 0.2], max: [0.2, 10.2, 4]}  # wall x-
  - box: {min: [14, 0, 0.2], max: [14.2, 10.2, 4]}  # wall x+
  - box: {min: [0.2, 0, 0.2], max: [14, 0.2, 4]}  # wall y-
  - box: {min: [0.2, 10, 0.2], max: [14, 10.2, 4]}  # wall y+
  # columns
  - box: {min: [2.2, 2.2, 0.2], max: [2.8, 2.8, 4]}
  - box: {min: [2.2, 4.8, 0.2], max: [2.8, 5.4, 4]}
  - box: {min: [2.2, 7.4, 0.2], max: [2.8, 8, 4]}
  - box: {min: [4.6, 2.2, 0.2], max: [5.2, 2.8, 4]}
  - box: {min: [4.6, 4.8, 0.2], max: [5.2, 5.4, 4]}
  - box: {min: [4.6, 7.4, 0.2], max: [5.2, 8, 4]}
  - box: {min: [7, 2.2, 0.2], max: [7.6, 2.8, 4]}
  - box: {min: [7, 4.8, 0.2], max: [7.6, 5.4, 4]}
  - box: {min: [7, 7.4, 0.2], max: [7.6, 8, 4]}
  - box: {min: [9.4, 2.2, 0.2], max: [10, 2.8, 4]}
  - box: {min: [9.4, 4.8, 0.2], max: [10, 5.4, 4]}
  - box: {min: [9.4, 7.4, 0.2], max: [10, 8, 4]}
  - box: {min: [11.8, 2.2, 0.2], max: [12.4, 2.8, 4]}
  - box: {min: [11.8, 4.8, 0.2], max: [12.4, 5.4, 4]}
  - box: {min: [11.8, 7.4, 0.2], max: [12.4, 8, 4]}
start: {position: [1.1, 1.1, 1.5], yaw_deg: 20, pitch_deg: 0}
