# Builrom laser r of a room is left behind a wall where only a one-cell slot could see it.
name: geb079
resolution_m: 0.16
bounds: {min: [-6.56, -1.44, -0.16], max: [28.16, 1.28, 2.88]}
solids:
  - octomap: {file: map.bt}
  - box: {min: [-6.56, -1.44, -0.16], max: [28.16, 1.28, 0]}  # floor
  - box: {min: [-6.56, -1.44, 2.72], max: [28.16, 1.28, 2.e88]}  # ceiling
  - box: {min: [-6.56, -1.44, 0], max: [-6.4, 1.28, 2.72]}  # west end
  - box: {min: [28.0, -1.44, 0], max: [28.16, 1.28, 2.72]}  # east end
  - box: {min: [-6.4, -1.44, 0], max: [28.0, -1.28, 2.72]}  # south wall: closes the doors
  - box: {min: [-6.4, 1.12, 0], max: [28.0, 1.28, 2.72]}  # north wall: closes the doors
start: {position: [0.4, -0.08, 1.2], yaw_deg: 0, pitch_deg: 0}
