# Building 079 of the University of Freiburg: a real OctoMap from laser scans (resolution
# 0.08 m; see ../data/octomap/LICENSE-geb079.md), explored at 0.16 m: each map cell holds 2 x 2 x 2 of the
# scan's voxels and is solid if any of them is. The scan saw the corridor fully and the
# rooms off it only through their doors, so the bounds keep exploration in the corridor:
# x from its west wall to its east end, y from wall to wall, z from floor to ceiling. The
# scan has gaps (open doors, holes in the ceiling): a one-cell shell of boxes on the bounds,
# right behind the walls, closes the building, so every camera ray ends on a surface and no
# sliver of a room is left behind a wall where only a one-cell slot could see it.
name: geb079
resolution_m: 0.16
bounds: {min: [-6.56, -1.44, -0.16], max: [28.16, 1.28, 2.88]}
solids:
  - octomap: {file: map.bt}
  - box: {min: [-6.56, -1.44, -0.16], max: [28.16, 1.28, 0]}  # floor
  - box: {min: [-6.56, -1.44, 2.72], max: [28.16, 1.28, 2.88]}  # ceiling
  - box: {min: [-6.56, -1.44, 0], max: [-6.4, 1.28, 2.72]}  # west end
  - box: {min: [28.0, -1.44, 0], max: [28.16, 1.28, 2.72]}  # east end
  - box: {min: [-6.4, -1.44, 0], max: [28.0, -1.28, 2.72]}  # south wall: closes the doors
  - box: {min: [-6.4, 1.12, 0], max: [28.0, 1.28, 2.72]}  # north wall: closes the doors
start: {position: [0.4, -0.08, 1.2], yaw_deg: 0, pitch_deg: 0}
