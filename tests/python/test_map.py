"""The occupancy map and the dense grid from Python: integrating a depth image, queries,
files, grids and frontier cells, and the errors bad input raises."""

import os
import pathlib

import numpy as np
import pytest

import harmex

K = harmex.Intrinsics.from_hfov(32, 24, 60.0)
# A camera at the centre of voxel (0, 0, 0) looking along +x.
ORIGIN = (0.1, 0.1, 0.1)
POSE = harmex.camera_pose(ORIGIN, 0.0, 0.0)


def wall_map(distance_m=2.0):
    """A map that has seen a wall square-on at distance_m: every pixel's z-depth is the
    distance along the optical axis, so the points lie on the plane x = 0.1 + distance_m."""
    m = harmex.OccupancyMap(resolution_m=0.2)
    depth = np.full((K.height, K.width), distance_m, dtype=np.float32)
    stats = m.integrate_depth(depth, K, POSE, max_range_m=5.0)
    return m, stats


def test_camera_pose_looks_along_yaw():
    T = harmex.camera_pose((1, 2, 3), 90.0, 0.0)
    assert T.shape == (4, 4)
    np.testing.assert_allclose(T[:3, 3], [1, 2, 3])
    # The optical axis (camera z) points along world +y at yaw 90.
    np.testing.assert_allclose(T[:3, 2], [0, 1, 0], atol=1e-12)


def test_wall_at_known_distance_is_occupied_and_the_cells_before_it_free():
    m, stats = wall_map(2.0)
    assert stats["rays_cast"] == K.width * K.height
    assert stats["skipped"] == 0
    # The wall x = 2.1 lies in the voxel [2.0, 2.2).
    assert m.state_at((2.1, 0.1, 0.1)) == harmex.OCCUPIED
    for x in np.arange(0.3, 2.0, 0.2):
        assert m.state_at((x, 0.1, 0.1)) == harmex.FREE, x
    # Behind the wall and beside the view nothing is known.
    assert m.state_at((2.5, 0.1, 0.1)) == harmex.UNKNOWN
    assert m.state_at((-1.0, 0.1, 0.1)) == harmex.UNKNOWN
    states = m.states_at(np.array([[1.1, 0.1, 0.1], [2.1, 0.1, 0.1], [3.1, 0.1, 0.1]]))
    assert states.tolist() == [harmex.FREE, harmex.OCCUPIED, harmex.UNKNOWN]
    assert m.resolution_m == pytest.approx(0.2)
    assert m.integration_ops == K.width * K.height


def test_invalid_pixels_are_skipped_and_beams_beyond_range_mark_nothing():
    m = harmex.OccupancyMap()
    depth = np.full((K.height, K.width), 2.0, dtype=np.float32)
    depth[0, 0] = np.nan
    depth[0, 1] = 0.0
    stats = m.integrate_depth(depth, K, POSE, max_range_m=5.0)
    assert stats["skipped"] == 2
    far = harmex.OccupancyMap()
    far.integrate_depth(np.full((K.height, K.width), 4.0, np.float32), K, POSE, max_range_m=1.0)
    assert far.state_at((0.5, 0.1, 0.1)) == harmex.FREE
    assert far.state_at((4.1, 0.1, 0.1)) == harmex.UNKNOWN
    assert len(far.occupied_centers()) == 0


def test_float64_depth_is_accepted():
    m = harmex.OccupancyMap()
    m.integrate_depth(np.full((K.height, K.width), 2.0), K, POSE)
    assert m.state_at((2.1, 0.1, 0.1)) == harmex.OCCUPIED


def test_bad_depth_images_raise():
    m = harmex.OccupancyMap()
    with pytest.raises(harmex.InvalidArgument, match=r"\(24, 32\)"):
        m.integrate_depth(np.ones((10, 10), np.float32), K, POSE)
    with pytest.raises(harmex.InvalidArgument, match="float"):
        m.integrate_depth(np.ones((K.height, K.width), np.int32), K, POSE)
    with pytest.raises(ValueError):  # an InvalidArgument is a ValueError too
        m.integrate_depth(np.ones((K.height, K.width, 1), np.float32), K, POSE)
    with pytest.raises(harmex.Error, match="4 x 4"):
        m.integrate_depth(np.ones((K.height, K.width), np.float32), K, np.eye(3))
    skewed = POSE.copy()
    skewed[0, 0] = 2.0
    with pytest.raises(harmex.Error):
        m.integrate_depth(np.ones((K.height, K.width), np.float32), K, skewed)
    with pytest.raises(harmex.InvalidArgument):
        m.state_at((1.0, 2.0))
    with pytest.raises(harmex.InvalidArgument):
        harmex.OccupancyMap(resolution_m=0.0)
    assert issubclass(harmex.Error, Exception)
    assert issubclass(harmex.InvalidArgument, harmex.Error)


def test_save_and_load_round_trip(tmp_path):
    m, _ = wall_map(1.6)
    path = tmp_path / "wall.bt"
    m.save(str(path))
    loaded = harmex.OccupancyMap.load(str(path))
    assert loaded.resolution_m == pytest.approx(0.2)
    assert loaded.state_at((1.7, 0.1, 0.1)) == harmex.OCCUPIED
    assert loaded.state_at((0.9, 0.1, 0.1)) == harmex.FREE
    assert loaded.num_leaves == m.num_leaves
    np.testing.assert_allclose(sorted(map(tuple, loaded.occupied_centers())),
                               sorted(map(tuple, m.occupied_centers())))


def test_loading_bad_files_raises_with_the_file_named(tmp_path):
    missing = tmp_path / "missing.bt"
    with pytest.raises(harmex.IoError, match="missing.bt"):
        harmex.OccupancyMap.load(str(missing))
    garbage = tmp_path / "garbage.bt"
    garbage.write_bytes(b"not an octomap at all\n" * 4)
    with pytest.raises(harmex.ParseError, match="garbage.bt"):
        harmex.OccupancyMap.load(str(garbage))


def test_grid_and_frontier_of_the_wall_map():
    m, _ = wall_map(2.0)
    grid = m.grid(bounds=((0.0, 0.0, 0.0), (2.4, 0.4, 0.4)))
    assert grid.shape == (12, 2, 2)
    states = grid.states
    assert states.shape == (12, 2, 2) and states.dtype == np.uint8
    assert states[10, 0, 0] == harmex.OCCUPIED
    assert (states[1:10, 0, 0] == harmex.FREE).all()
    assert states[11, 0, 0] == harmex.UNKNOWN  # behind the wall
    # Each frontier cell is free with an unknown face neighbour inside the grid.
    frontier = grid.frontier_cells()
    assert frontier.shape[1] == 3 and len(frontier) > 0
    padded = np.pad(states, 1, constant_values=harmex.OCCUPIED)
    for x, y, z in frontier:
        assert states[x, y, z] == harmex.FREE
        around = [padded[x + 1 + dx, y + 1 + dy, z + 1 + dz] for dx, dy, dz in
                  [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]]
        assert harmex.UNKNOWN in around
    centers = grid.frontier_centers()
    np.testing.assert_allclose(centers, (frontier + 0.5) * 0.2 + grid.origin_m)
    assert grid.cell_of(centers[0]) == tuple(frontier[0])
    assert grid.cell_of((9.0, 0.0, 0.0)) is None


def test_grid_from_an_array():
    states = np.zeros((4, 3, 2), np.uint8)
    states[1:, :, :] = harmex.FREE
    states[3, 2, 1] = harmex.OCCUPIED
    grid = harmex.DenseGrid(states, origin_m=(1.0, 2.0, 3.0), cell_m=0.5)
    np.testing.assert_array_equal(grid.states, states)
    assert grid.state((3, 2, 1)) == harmex.OCCUPIED
    assert grid.state((9, 9, 9)) == harmex.OCCUPIED  # outside is a wall
    assert grid.count(harmex.FREE) == 4 * 3 * 2 - 6 - 1
    np.testing.assert_allclose(grid.center((0, 0, 0)), [1.25, 2.25, 3.25])
    # The frontier is the free layer next to the unknown one.
    assert sorted(set(grid.frontier_cells()[:, 0])) == [1]
    with pytest.raises(harmex.InvalidArgument, match="expected 0"):
        harmex.DenseGrid(np.full((2, 2, 2), 3, np.uint8))
    with pytest.raises(harmex.InvalidArgument, match="integer"):
        harmex.DenseGrid(np.zeros((2, 2, 2), np.float32))
    with pytest.raises(harmex.InvalidArgument, match="3-D"):
        harmex.DenseGrid(np.zeros((2, 2), np.uint8))


def test_ot_files_round_trip_too(tmp_path):
    m, _ = wall_map(1.0)
    path = tmp_path / "wall.ot"
    m.save(path)  # a path-like works as well as a str
    loaded = harmex.OccupancyMap.load(path)
    assert loaded.state_at((1.1, 0.1, 0.1)) == harmex.OCCUPIED
    assert loaded.state_at((0.5, 0.1, 0.1)) == harmex.FREE


def test_the_real_geb079_map(tmp_path):
    """The Freiburg building 079 OctoMap (data/octomap): loads, resamples, and its harmonic
    field from a free cell in the corridor leads to a frontier."""
    data = pathlib.Path(os.environ.get("HARMEX_SHARED_DATA_DIR",
                                       pathlib.Path(__file__).resolve().parents[2] / "data"))
    m = harmex.OccupancyMap.load(str(data / "octomap" / "geb079.bt"))
    assert m.resolution_m == pytest.approx(0.08, abs=1e-6)
    occupied = m.occupied_centers()
    assert len(occupied) > 10000
    assert (m.states_at(occupied[::97]) == harmex.OCCUPIED).all()
    grid = m.grid(coarsen_levels=1)
    assert grid.cell_m == pytest.approx(0.16, abs=1e-6)
    states = grid.states
    free = np.argwhere(states == harmex.FREE)
    centers = free * grid.cell_m + grid.origin_m + 0.5 * grid.cell_m
    sensor = centers[np.argmin(np.linalg.norm(centers - (10.0, 0.0, 1.0), axis=1))]
    plan = harmex.harmonic_plan(grid, sensor)
    assert plan.reached_frontier, plan.status
    phi = plan.phi
    # To the solve's accuracy (a relative residual of 1e-6): far from the sensor phi is ~0.
    assert np.nanmin(phi) >= -1e-12 and np.nanmax(phi) == 1.0
    assert plan.summary["interior_cells"] > 50000
    assert tuple(plan.target_cell) in set(map(tuple, grid.frontier_cells()))
