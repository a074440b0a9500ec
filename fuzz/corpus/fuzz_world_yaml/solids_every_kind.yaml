name: every_kind
resolution_m: 0.2
bounds: {min: [0, 0, 0], max: [3, 3, 2]}
solids:
  - box: {min: [0, 0, 0], max: [3, 3, 0.2], texture: none}
  - octomap: {file: map.bt, texture: noise}
  - mesh: {file: mesh.obj, scale: 0.5, translation: [1, 2, 0], texture: none}
start: {position: [1.5, 1.5, 1.1], yaw_deg: 30, pitch_deg: -10}
camera: {width: 64, height: 48, hfov_deg: 65, max_range_m: 4.0, depth_noise: 0.01, baseline_m: 0.12, stereo_width: 256, stereo_height: 192, image_noise_grey: 2}
scan_spacing_m: 0.25
mode: 2d
