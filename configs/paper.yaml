# The paper's configuration: Shade & Newman, "Choosing Where To Go: Complete 3D Exploration
# With Stereo", ICRA 2011, as far as its text tells. `--preset paper` on harmex explore,
# bench (passed to every run), field and config dump. A settings file like any --config
# (`harmex config dump --preset paper` prints the whole of it); applied after the world
# file's camera, scan_spacing_m and mode, and before --config and --set, which override it.
# Each key says where in the paper it comes from; what the paper leaves unsaid keeps
# harmex's default (see the end of this file).
#
# Not a setting: the 0.2 m voxels (VII-A: "the highest resolution voxels were 20 x 20 x 20
# cm"). The voxel size is the world's resolution_m, like its bounds (the map is built on the
# world's grid, and the ground truth with it); paper_room and paper_room_51 are at 0.2 m.
camera:
  width: 512    # VII-B: "Images were captured at a resolution of 512 x 384"
  height: 384   # VII-B, the same
  hfov_deg: 65  # VII-B: "a colour PointGrey Bumblebee2 stereo camera with 65 deg horizontal field of view"
explorer:
  # VII-A gives no spacing; Table I does: 40.4 m / 90 scans = 0.45 m a scan (this method),
  # 62.1 m / 130 = 0.48 m (frontier).
  scan_spacing_m: 0.5
  # II, "Move: Sensor is moved along path to new pose": the camera looks along the
  # streamline on the way, and into the unknown at its end (IV-D: the streamline "must
  # terminate in a frontier voxel"); not at the target once in sight, harmex's default.
  look_at_target: false
  view_standoff_m: 0  # IV-D: the streamline's end is the frontier voxel itself
  # II: the loop is Scan, Integrate, Boundaries, Solve, Plan path, Move, every scan; VII-A:
  # every cell "must be updated iteratively at each exploration step". harmex's default
  # keeps a good course without solving.
  plan_on_course: true
  map:
    prob_hit: 0.7   # VI, Eq. (13): l_occ = 0.85 = logit(0.7)
    prob_miss: 0.4  # VI, Eq. (13): l_free = -0.4 = logit(0.4)
    discretize: false  # VI: "For each pixel in the depth image, a beam is cast"
planners:
  harmonic:
    solver:
      type: gauss-seidel  # IV-C: "faster convergence can be achieved if we use the latest available values - the Gauss-Seidel method"
      neumann: mirror     # IV-C, Eq. (9): fictitious mirror values at the walls
      stop_rule: max-relative-change  # IV-C, Eq. (10): "We terminate based on the maximum relative error at each timestep"
      max_relative_change: 1e-4       # IV-C: "A precision of eps_t = 10^-4 was found to be acceptable"
    streamline:
      tracer: gradient  # IV-D: "we move down the steepest gradient", v = grad phi
  frontier:
    # VII-A: "for N poses it must perform N * W * H raytracing operations where the sensor
    # image resolution is W x H pixels".
    rays_w: 512  # W: the image's width (VII-B)
    rays_h: 384  # H: its height
    # N is not given; Table I's 51e6 planning ops over 130 scans are 3.9e5 rays a plan, two
    # poses of 512 x 384 (assuming a plan a scan, as harmex's frontier planner makes).
    candidates: 2
#
# Left at harmex's defaults, the paper being silent on them:
# - camera.max_range_m (the world's: 5 m on paper_room) and camera.depth_noise (the world's;
#   VII-A's simulator is not described, and --sensor stereo is a command-line choice);
# - planners.harmonic.warm_start (true: each solve starts from the last field). Table I's
#   99e6 planning ops over 90 scans are 1.1e6 cell updates a scan: 8 sweeps of the 51^3
#   grid, or 130 of paper_room's 8,532 free cells, which suggests a warm start;
# - planners.harmonic.streamline.max_tightenings (3): harmex re-solves tighter when the
#   streamline stalls short of a frontier; the paper's steepest descent has no such guard;
# - explorer.robot_radius_m (0: a point; VII-B's camera was carried by hand);
# - planners.frontier.min_pitch_deg, max_pitch_deg and keep_goal (the pose kept from the
#   last plan is scored again, as one more candidate).
