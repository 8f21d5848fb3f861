"""Cell-linked list: sorting invariants and neighbour completeness vs brute force."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sphlink.sph.cells import CellList, counting_sort, make_grid


def _brute_pairs(pos: np.ndarray, radius: float) -> set[tuple[int, int]]:
    d = pos[:, None, :] - pos[None, :, :]
    rr2 = np.einsum("abk,abk->ab", d, d)
    i, j = np.nonzero((rr2 <= radius * radius) & ~np.eye(len(pos), dtype=bool))
    return set(zip(i.tolist(), j.tolist(), strict=True))


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), dim=st.sampled_from([2, 3]), half=st.booleans(),
       n=st.integers(2, 300), nb_frac=st.floats(0.0, 0.6), spread=st.floats(0.5, 8.0))
def test_neighbours_complete_vs_brute_force(seed, dim, half, n, nb_frac, spread):
    rng = np.random.default_rng(seed)
    h = 0.1
    pos = rng.uniform(0.0, spread * h, (n, 3)) - 0.3
    if dim == 2:
        pos[:, 1] = 0.25
    nb = int(nb_frac * n)
    cells = CellList(h if half else 2 * h, 2 if half else 1, np.array([-1.0, -1.0, -1.0]), n)
    perm = cells.divide(pos, nb, n, sort_bound=True)
    # The permutation keeps the two parts and is a bijection.
    assert sorted(perm[:nb].tolist()) == list(range(nb))
    assert sorted(perm[nb:].tolist()) == list(range(nb, n))
    sorted_pos = pos[perm]
    offsets, neigh = cells.neighbour_lists(sorted_pos, 2 * h)
    got = {(i, int(j)) for i in range(n) for j in neigh[offsets[i]:offsets[i + 1]]}
    assert got == _brute_pairs(sorted_pos, 2 * h)
    counts = cells.neighbour_counts(sorted_pos, 2 * h)
    np.testing.assert_array_equal(counts, np.diff(offsets))


def test_cells_sorted_and_begin_consistent():
    rng = np.random.default_rng(1)
    n, nb = 500, 120
    pos = rng.uniform(0.0, 1.0, (n, 3))
    cells = CellList(0.1, 1, np.zeros(3), n)
    perm = cells.divide(pos, nb, n, sort_bound=True)
    c = cells.cell[:n]
    assert np.all(np.diff(c[:nb]) >= 0) and np.all(np.diff(c[nb:]) >= 0)
    g = cells.grid
    spos = pos[perm]
    idx = np.floor((spos - np.asarray(g.origin)) / g.cell_size).astype(int)
    lin = idx[:, 0] + g.shape[0] * (idx[:, 1] + g.shape[1] * idx[:, 2])
    np.testing.assert_array_equal(lin, c)
    for begin, lo, hi in ((cells.begin_b, 0, nb), (cells.begin_f, nb, n)):
        assert begin[0] == lo and begin[-1] == hi
        for cell in np.unique(c[lo:hi]):
            members = np.nonzero(c[lo:hi] == cell)[0] + lo
            assert begin[cell] == members[0] and begin[cell + 1] == members[-1] + 1


def test_counting_sort_is_stable():
    cell = np.array([3, 1, 3, 0, 1, 3], np.int64)
    perm = np.zeros(6, np.int64)
    begin = np.zeros(5, np.int64)
    counting_sort(cell, 0, 6, 4, perm, begin)
    np.testing.assert_array_equal(perm, [3, 1, 4, 0, 2, 5])
    np.testing.assert_array_equal(begin, [0, 1, 3, 3, 6])
    np.testing.assert_array_equal(cell, [0, 1, 1, 3, 3, 3])


def test_boundary_not_resorted_unless_asked_and_grid_kept():
    rng = np.random.default_rng(2)
    n, nb = 200, 50
    pos = rng.uniform(0.0, 1.0, (n, 3))
    cells = CellList(0.2, 1, np.zeros(3), n)
    perm = cells.divide(pos, nb, n, sort_bound=True)
    pos = pos[perm]
    grid = cells.grid
    pos[nb:] += rng.uniform(-0.01, 0.01, (n - nb, 3))
    perm2 = cells.divide(pos, nb, n, sort_bound=False)
    np.testing.assert_array_equal(perm2[:nb], np.arange(nb))
    assert cells.grid is grid and cells.regrids == 1


def test_grid_anchored_and_covering():
    g = make_grid(np.array([0.31, 0.02, -0.5]), np.array([1.2, 0.02, 0.4]), np.array([-0.05, 0.0, -1.0]), 0.1, 1)
    o = np.asarray(g.origin)
    k = (o - np.array([-0.05, 0.0, -1.0])) / 0.1
    np.testing.assert_allclose(k, np.round(k), atol=1e-9)
    assert g.contains(np.array([0.31, 0.02, -0.5]), np.array([1.2, 0.02, 0.4]))


def test_neighbour_radius_beyond_reach_rejected():
    cells = CellList(0.1, 1, np.zeros(3), 10)
    pos = np.random.default_rng(0).uniform(0, 1, (10, 3))
    cells.divide(pos, 0, 10, sort_bound=True)
    with pytest.raises(ValueError, match="exceeds the search reach"):
        cells.neighbour_lists(pos, 0.2)
