"""Worlds from Python: loading a world file, the depth camera's view (the same numbers as
`harmex world render`), and ground-truth coverage of a map."""

import numpy as np
import pytest
from PIL import Image

import harmex


def test_world_properties(tiny_room):
    w = harmex.load_world(tiny_room)
    assert w.name == "tiny_room"
    assert w.resolution_m == pytest.approx(0.2)
    lo, hi = w.bounds
    np.testing.assert_allclose(lo, [0, 0, 0])
    np.testing.assert_allclose(hi, [4.4, 3.4, 2.4])
    np.testing.assert_allclose(w.start_position, [1.0, 1.0, 1.1])
    assert (w.intrinsics.width, w.intrinsics.height) == (128, 96)
    assert w.max_range_m == pytest.approx(4.0)
    assert w.is_inside_solid((2.1, 0.5, 1.0))  # the partition
    assert not w.is_inside_solid((1.0, 1.0, 1.1))


def test_depth_of_a_known_wall(tiny_room):
    w = harmex.World(tiny_room)
    depth = w.render_depth((1.0, 1.0, 1.1), 0.0, 0.0)
    assert depth.shape == (96, 128) and depth.dtype == np.float32
    # The partition's face x = 2.0 is 1 m ahead, seen square-on: every pixel that hits it
    # has z-depth 1 m (plus the simulator's 1 mm surface bias along the ray).
    assert depth[48, 64] == pytest.approx(1.0, abs=2e-3)
    assert np.isfinite(depth).all()  # a closed room: every ray hits
    same = w.render_depth(pose=harmex.camera_pose((1.0, 1.0, 1.1), 0.0, 0.0))
    np.testing.assert_array_equal(depth, same)


def test_rendered_depth_matches_the_cli(cli, tiny_room, tmp_path):
    pose = (1.0, 1.0, 1.1, 30.0, -10.0)
    png = tmp_path / "depth.png"
    cli("world", "render", tiny_room, "--pose", *pose, "--out", png, "--mm")
    cli_mm = np.asarray(Image.open(png)).astype(np.int64)
    w = harmex.World(tiny_room)
    depth = w.render_depth(pose[:3], pose[3], pose[4]).astype(np.float64)
    assert cli_mm.shape == depth.shape
    # The CLI's PNG: millimetres rounded half away from zero, clamped to [1, 65535], 0 = no hit.
    mm = np.where(np.isfinite(depth), np.clip(np.floor(1000.0 * depth + 0.5), 1, 65535), 0)
    np.testing.assert_array_equal(cli_mm, mm.astype(np.int64))
    assert (cli_mm > 0).all() and cli_mm.min() < cli_mm.max()


def test_rendered_depth_integrates_into_a_map_the_world_covers(tiny_room):
    w = harmex.World(tiny_room)
    K = w.intrinsics
    pose = harmex.camera_pose(w.start_position, w.start_yaw_deg, w.start_pitch_deg)
    m = harmex.OccupancyMap(resolution_m=w.resolution_m)
    before = w.coverage(m)
    assert before["surface_seen"] == 0
    m.integrate_depth(w.render_depth(pose=pose), K, pose, w.max_range_m)
    after = w.coverage(m)
    assert 0.0 < after["surface_fraction"] < 1.0
    assert after["surface_seen"] > 0 and after["free_seen"] > 0
    assert m.state_at((2.1, 1.0, 1.1)) == harmex.OCCUPIED  # the partition ahead


def test_bad_worlds_and_poses_raise(tiny_room, tmp_path):
    with pytest.raises(harmex.IoError, match="no_such_world"):
        harmex.load_world("no_such_world")
    bad = tmp_path / "bad.yaml"
    bad.write_text(open(tiny_room).read() + "colour: blue\n")
    with pytest.raises(harmex.ParseError, match="bad.yaml"):
        harmex.load_world(str(bad))
    w = harmex.World(tiny_room)
    with pytest.raises(harmex.InvalidArgument, match="pitch"):
        w.render_depth((1.0, 1.0, 1.1), 0.0, 120.0)
    with pytest.raises(harmex.InvalidArgument):
        w.render_depth((1.0, 1.0, 1.1), pose=np.eye(4))
    with pytest.raises(harmex.InvalidArgument):
        w.render_depth()


def test_shipped_worlds_load_by_name():
    w = harmex.load_world("paper_room")
    assert w.name == "paper_room"
    assert w.file.endswith("paper_room.yaml")
