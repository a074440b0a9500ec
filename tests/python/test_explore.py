"""The exploration loop from Python: the same runs as `harmex explore`, planners written in
Python behind the C++ Planner interface, the GIL released while the loop runs, and the
errors bad input raises."""

import json
import os
import pathlib
import signal
import threading
import time

import numpy as np
import pytest

import harmex


def cli_metrics(cli, tiny_room, tmp_path, planner, seed):
    out = tmp_path / f"cli-{planner}-{seed}"
    cli("explore", "--world", tiny_room, "--planner", planner, "--seed", seed, "--out", out,
        "--quiet")
    metrics = json.loads((out / "metrics.json").read_text())
    path = np.loadtxt(out / "path.csv", delimiter=",", skiprows=1, usecols=(0, 1, 2), ndmin=2)
    return metrics, path


def without_times(metrics):
    return {k: v for k, v in metrics.items() if k != "time_s"}


@pytest.mark.parametrize("planner,seed", [("harmonic", 0), ("nearest-frontier", 0),
                                          ("frontier", 3)])
def test_explore_gives_the_clis_run(cli, tiny_room, tmp_path, planner, seed):
    run = harmex.explore(tiny_room, planner=planner, seed=seed)
    metrics, path = cli_metrics(cli, tiny_room, tmp_path, planner, seed)
    assert run.termination == "complete"
    assert set(run.metrics) == set(metrics)
    assert run.metrics["path_length_m"] == metrics["path_length_m"]
    assert without_times(run.metrics) == without_times(metrics)
    assert run.path.shape == path.shape
    np.testing.assert_allclose(run.path, path, rtol=1e-8, atol=0)  # path.csv: 9 digits
    assert run.metrics["explored_surface_fraction"] > 0.99


def test_paper_room_with_the_default_planner_gives_the_clis_metrics(cli, tmp_path):
    """The issue's check on the paper's room: no planner named on either side, so the
    defaults of harmex.explore and harmex explore must agree too."""
    run = harmex.explore("paper_room", seed=0)
    out = tmp_path / "cli-paper-room"
    cli("explore", "--world", "paper_room", "--seed", 0, "--out", out, "--quiet")
    metrics = json.loads((out / "metrics.json").read_text())
    assert run.termination == "complete"
    assert metrics["planner"] == run.metrics["planner"] == "frontier-tour"
    assert without_times(run.metrics) == without_times(metrics)


def test_the_run_folder_is_the_clis(tiny_room, tmp_path):
    run = harmex.explore(harmex.World(pathlib.Path(tiny_room)), planner="nearest-frontier",
                         out=tmp_path / "run")
    written = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert without_times(written) == without_times(run.metrics)
    for name in ("path.csv", "trace.csv", "map.bt", "config.yaml", "scans.bin"):
        assert (tmp_path / "run" / name).is_file(), name
    m = harmex.OccupancyMap.load(str(tmp_path / "run" / "map.bt"))
    assert m.num_leaves == run.map.num_leaves
    assert len(run.scan_positions) == run.metrics["scans"]


def nearest_by_straight_line(request):
    """Goes to the reachable frontier cell nearest the sensor in a straight line."""
    d = np.linalg.norm(request.frontier_centers - request.sensor_position, axis=1)
    return request.frontier[int(np.argmin(d))]


class FarthestPath:
    """Goes to the farthest reachable frontier cell, returning the path itself."""
    name = "farthest"

    def __init__(self):
        self.calls = 0

    def plan(self, request):
        self.calls += 1
        assert request.states.shape == request.grid.shape
        assert request.reachable[request.sensor_cell]
        d = np.linalg.norm(request.frontier_centers - request.sensor_position, axis=1)
        path = request.path_to(request.frontier[int(np.argmax(d))])
        assert path is not None
        return path


def test_a_python_planner_completes_the_tiny_room(tiny_room):
    run = harmex.explore(tiny_room, planner=nearest_by_straight_line)
    m = run.metrics
    assert run.termination == "complete", m["termination_message"]
    assert m["planner"] == "python:nearest_by_straight_line"
    assert m["explored_surface_fraction"] == pytest.approx(1.0)
    assert m["frontier_cells_left"] == 0
    assert m["path_length_m"] > 0 and run.path.shape[1] == 3
    # The path stays in the world's free space.
    w = harmex.World(tiny_room)
    assert not any(w.is_inside_solid(p) for p in run.path)


def test_a_python_planner_returning_paths_completes_the_tiny_room(tiny_room):
    planner = FarthestPath()
    run = harmex.explore(tiny_room, planner=planner)
    assert run.termination == "complete", run.metrics["termination_message"]
    assert run.metrics["planner"] == "python:farthest"
    assert 0 < planner.calls <= run.metrics["replans"]
    assert run.metrics["explored_surface_fraction"] == pytest.approx(1.0)


def test_python_planner_errors_reach_the_caller(tiny_room):
    def broken(request):
        raise RuntimeError("my planner broke")
    with pytest.raises(RuntimeError, match="my planner broke"):
        harmex.explore(tiny_room, planner=broken)
    with pytest.raises(harmex.InvalidArgument, match="expected a target cell"):
        harmex.explore(tiny_room, planner=lambda r: "north")
    with pytest.raises(harmex.InvalidArgument, match="not a free cell"):
        harmex.explore(tiny_room, planner=lambda r: (0, 0, 0))  # a wall cell
    with pytest.raises(harmex.InvalidArgument, match="leaves free space"):
        harmex.explore(tiny_room, planner=lambda r: np.array([[10.0, 1.0, 1.1]]))
    # None: no target, so the run ends at the first plan it is asked for (the scans before
    # looked around from a start on a frontier cell, which no planner is asked about).
    asked = []
    run = harmex.explore(tiny_room, planner=lambda r: asked.append(r.sensor_cell))
    assert run.termination == "unreachable_frontiers"
    assert "chose no target" in run.metrics["termination_message"]
    assert len(asked) == 1


def test_settings_and_their_errors(tiny_room):
    run = harmex.explore(pathlib.Path(tiny_room), planner="harmonic", explorer__max_scans=3)
    assert run.termination == "max_scans" and run.metrics["scans"] == 3
    run = harmex.explore(tiny_room, settings={"explorer.max_scans": 2, "explorer.mode_2d": True})
    assert run.metrics["scans"] == 2 and run.metrics["mode"] == "2d"
    with pytest.raises(harmex.ParseError, match="no_such_key"):
        harmex.explore(tiny_room, settings={"explorer.no_such_key": 1})
    with pytest.raises(harmex.InvalidArgument, match="planner"):
        harmex.explore(tiny_room, planner="no-such-planner")
    with pytest.raises(harmex.InvalidArgument, match="sensor"):
        harmex.explore(tiny_room, sensor="lidar")
    with pytest.raises(harmex.InvalidArgument, match="inside a solid"):
        harmex.explore(tiny_room, start=(2.1, 0.5, 1.0))
    with pytest.raises(harmex.InvalidArgument):
        harmex.explore(tiny_room, planner=42)


def test_progress_is_reported_after_every_scan(tiny_room):
    seen = []
    run = harmex.explore(tiny_room, planner="nearest-frontier", progress=seen.append)
    scans = [p["scans"] for p in seen]
    assert scans == sorted(scans) and scans[-1] == run.metrics["scans"]
    assert seen[-1]["path_length_m"] == pytest.approx(run.metrics["path_length_m"])


def test_the_loop_runs_without_the_gil():
    """While explore runs in a thread, the main thread keeps running Python: it would stall
    for the whole run (about a second on paper_room) if the loop held the GIL."""
    done = threading.Event()
    result = {}

    def work():
        t0 = time.perf_counter()
        result["run"] = harmex.explore("paper_room", planner="harmonic")
        result["duration"] = time.perf_counter() - t0
        done.set()

    thread = threading.Thread(target=work)
    last = time.perf_counter()
    longest_gap = 0.0
    thread.start()
    while not done.is_set():
        time.sleep(0.001)
        now = time.perf_counter()
        longest_gap = max(longest_gap, now - last)
        last = now
    thread.join()
    assert result["run"].termination == "complete"
    assert longest_gap < 0.5 * result["duration"], (longest_gap, result["duration"])


def test_ctrl_c_stops_the_run():
    """SIGINT while the loop runs (no Python code running in it) stops it at the next scan
    with KeyboardInterrupt; paper_room_51 would take 20 s or more to the end."""
    timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
    t0 = time.perf_counter()
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            harmex.explore("paper_room_51", planner="harmonic")
    finally:
        timer.cancel()
    assert time.perf_counter() - t0 < 6.0
