"""Measurement tools on synthetic particle blocks with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.measure import front_position, interpolate, surface_along_line


def block_2d(dp=0.01, width=0.5, height=0.3):
    xs = np.arange(0, width + 1e-9, dp)
    zs = np.arange(0, height + 1e-9, dp)
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    pos = np.stack([X.ravel(), np.zeros(X.size), Z.ravel()], axis=1)
    return pos


def test_interpolation_linear_field_and_outside():
    dp, h = 0.01, 0.01 * 2**0.5
    pos = block_2d(dp)
    rho = np.full(len(pos), 1000.0)
    vel = np.zeros((len(pos), 3))
    vel[:, 0] = 2.0 + 3.0 * pos[:, 2]  # linear in z
    out = interpolate(np.array([[0.25, 0, 0.15], [0.25, 0, 0.9]]), pos, vel, rho, 1000 * dp * dp, h, 2, b=1e5)
    # interior: kernel sum ~ 1 and a linear field is reproduced by the symmetric lattice
    assert out["kernelsum"][0] == pytest.approx(1.0, abs=0.01)
    assert out["vel"][0, 0] == pytest.approx(2.0 + 3.0 * 0.15, rel=1e-6)
    assert out["press"][0] == pytest.approx(0.0, abs=1e-6)
    assert np.isnan(out["vel"][1]).all()  # far above the water: no value


def test_swl_surface_and_front():
    dp, h = 0.01, 0.01 * 2**0.5
    pos = block_2d(dp, width=0.5, height=0.3)
    rho = np.full(len(pos), 1000.0)
    m = 1000 * dp * dp
    z = surface_along_line([0.25, 0, -0.05], [0.25, 0, 0.6], 0.5 * dp, pos, rho, m, h, 2, massfluid=m)
    # the block's top row is at 0.30 and its particle volume reaches 0.305
    assert z[2] == pytest.approx(0.305, abs=0.5 * dp)
    x = surface_along_line([-0.05, 0, 0.03], [1.0, 0, 0.03], 0.5 * dp, pos, rho, m, h, 2, massfluid=m)
    assert x[0] == pytest.approx(0.505, abs=0.5 * dp)
    assert front_position(pos) == pytest.approx(0.5)
    assert surface_along_line([2, 0, 0], [3, 0, 0], dp, pos, rho, m, h, 2) is None
