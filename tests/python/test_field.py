"""The harmonic field and its streamline from Python (paper section IV): the analytic
corridor, the boundary values and the invariants the paper relies on (no local minima: the
streamline falls in phi all the way to a frontier cell)."""

import numpy as np
import pytest

import harmex


def corridor(n=12):
    """A straight corridor one cell wide: n - 1 free cells, then one unknown."""
    states = np.full((n, 1, 1), harmex.FREE, np.uint8)
    states[-1] = harmex.UNKNOWN
    return harmex.DenseGrid(states, origin_m=(0.0, 0.0, 0.0), cell_m=0.2)


def l_corridor():
    """A 3D L-shaped corridor, 2 x 2 cells in section, whose far end is unknown."""
    states = np.full((10, 10, 2), harmex.OCCUPIED, np.uint8)
    states[0:10, 0:2, :] = harmex.FREE  # along x
    states[8:10, 0:10, :] = harmex.FREE  # then along y
    states[8:10, 9, :] = harmex.UNKNOWN  # the unexplored end
    return harmex.DenseGrid(states, origin_m=(0.0, 0.0, 0.0), cell_m=0.2)


def test_corridor_phi_is_linear_from_the_sensor_to_the_frontier():
    grid = corridor()
    sensor = grid.center((0, 0, 0))
    plan = harmex.harmonic_plan(grid, sensor, settings={"solver.tolerance": 1e-12})
    phi = plan.phi
    assert phi.shape == grid.shape and phi.dtype == np.float64
    # Laplace in 1D: phi falls linearly from 1 at the sensor's cell to 0 at the frontier.
    np.testing.assert_allclose(phi[:11, 0, 0], 1.0 - np.arange(11) / 10.0, atol=1e-9)
    assert np.isnan(phi[11, 0, 0])  # unknown: outside the domain
    assert plan.roles[0, 0, 0] == harmex.ROLE_SOURCE
    assert plan.roles[10, 0, 0] == harmex.ROLE_FRONTIER
    assert plan.target_cell == (10, 0, 0)
    assert plan.summary["status"] == "converged"
    assert plan.summary["relative_residual"] <= 1e-12


def test_phi_bounds_and_boundary_values_on_an_l_corridor():
    grid = l_corridor()
    sensor_cell = (0, 0, 0)
    plan = harmex.harmonic_plan(grid, grid.center(sensor_cell))
    phi = plan.phi
    domain = ~np.isnan(phi)
    assert domain.sum() == (grid.states == harmex.FREE).sum()
    assert phi[domain].min() >= 0.0 and phi[domain].max() <= 1.0
    assert phi[sensor_cell] == 1.0
    frontier = grid.frontier_cells()
    assert len(frontier) == 4  # the free layer next to the unknown end
    assert all(phi[tuple(f)] == 0.0 for f in frontier)
    # Maximum principle: every other cell lies strictly between.
    inner = domain & (plan.roles == harmex.ROLE_INTERIOR)
    assert (phi[inner] > 0.0).all() and (phi[inner] < 1.0).all()


def test_streamline_falls_in_phi_and_ends_at_a_frontier_cell():
    grid = l_corridor()
    sensor = grid.center((0, 1, 1))
    plan = harmex.harmonic_plan(grid, sensor)
    assert plan.status == "reached-frontier" and plan.reached_frontier
    points = plan.streamline
    assert points.ndim == 2 and points.shape[1] == 3 and len(points) >= 2
    np.testing.assert_allclose(points[0], sensor)
    values = [plan.phi_at(p) for p in points]
    assert all(v is not None for v in values)
    assert all(b <= a + 1e-12 for a, b in zip(values, values[1:])), values
    assert values[0] > 0.9 and values[-1] < 0.1
    target = plan.target_cell
    assert target in set(map(tuple, grid.frontier_cells()))
    assert grid.cell_of(points[-1]) == target
    assert tuple(plan.streamline_cells[-1]) == target
    # Every point lies in a free cell: the path never enters a wall.
    for p in points:
        assert grid.state(grid.cell_of(p)) == harmex.FREE
    assert plan.length_m == pytest.approx(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def test_solver_settings_are_the_planners_keys():
    grid = l_corridor()
    plan = harmex.harmonic_plan(grid, grid.center((0, 0, 0)),
                                settings={"solver.type": "gauss-seidel",
                                          "streamline.tracer": "gradient"})
    assert plan.summary["solver"] == "gauss-seidel"
    assert plan.reached_frontier
    with pytest.raises(harmex.ParseError, match="settings"):
        harmex.harmonic_plan(grid, grid.center((0, 0, 0)), settings={"solver.no_such_key": 1})
    with pytest.raises(harmex.ParseError, match="tolerance"):
        harmex.harmonic_plan(grid, grid.center((0, 0, 0)), settings={"solver.tolerance": -1})


def test_bad_sensor_positions_raise():
    grid = l_corridor()
    with pytest.raises(harmex.InvalidArgument):
        harmex.harmonic_plan(grid, grid.center((5, 5, 0)))  # inside the wall
    with pytest.raises(harmex.InvalidArgument):
        harmex.harmonic_plan(grid, (100.0, 0.0, 0.0))  # outside the grid
    with pytest.raises(harmex.InvalidArgument, match="3 numbers"):
        harmex.harmonic_plan(grid, (0.1, 0.1))
