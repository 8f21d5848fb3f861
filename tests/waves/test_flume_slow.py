"""Slow SPH validation of the wavemaker (``pytest -m slow``; each run a few minutes on one thread).

References: first-order wave height H = 0.04 m from Biesel's transfer function (the stroke the piston is
given); second-order theory from Madsen (1971).  Tolerances are the issue's acceptance criteria.
"""

from __future__ import annotations

import numpy as np
import pytest

from . import flume

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def order1():
    return flume.flume_run(1)


@pytest.fixture(scope="module")
def order2():
    return flume.flume_run(2)


def test_first_order_height_within_5_percent(order1):
    """Zero-crossing wave heights after the ramp, before the beach reflection returns: within 5 % of H."""
    for x, r in order1["heights"].items():
        assert len(r["heights"]) >= 2, (x, r)
        assert r["mean_height"] == pytest.approx(flume.HEIGHT, rel=0.05), (x, r)
        assert np.mean(r["periods"]) == pytest.approx(flume.PERIOD, rel=0.02), (x, r)


def test_second_order_suppresses_free_harmonic(order1, order2):
    """The free second harmonic (wavenumber k₂ of 2ω) is much smaller with waveorder 2 (Madsen) than with 1."""
    ratio = order2["free2"] / order1["free2"]
    assert ratio < 0.5, (order1["free2"], order2["free2"])
    # the bound harmonic is the Stokes one in both cases (within the resolution of a coarse flume)
    assert order2["bound2"] == pytest.approx(order2["bound2_theory"], rel=0.5)


def test_awas_halves_reflection():
    """Wall flume: the wave height left after the wall-reflected train reaches the piston is at least halved."""
    off = flume.wall_run(False)
    on = flume.wall_run(True)
    ratio = np.mean(on["residual_h"]) / np.mean(off["residual_h"])
    assert ratio <= 0.5, (off["residual_h"], on["residual_h"])
