"""Slow SPH validation of the wavemaker (``pytest -m slow``; one thread: the first-order flume about 25 min, the
other runs about 5 min each; the damping flume 2 x ~6 min).

References (tolerances are the issue's acceptance criteria):

* first order: the bundled ``examples/waves2d/CasePistonFlume_Def.xml`` (DualSPHysics' 09_WavesPiston flume at
  its own depth 0.66 m, period 2 s and resolution dp = 0.02 m, truncated by a wall at x = 10.5 m), H = 0.13 m
  (H/L = 0.029, H/dp = 6.5), with the extrapolated wall density (``wall_density``, sphlink.sph.boundary): with
  DualSPHysics' DBC the bottom's density ratchets up in front of the paddle, lifts the water off it there and
  the waves come out 3-5 % low at this resolution (measured -2.7/-4.2/-5.3 % at the three gauges).
  The theoretical height is the ``waveheight`` H itself: the piston is given the
  stroke S = H/m₁ of Biesel's first-order transfer function (m₁ = 0.905 at kd = 0.917), so linear wavemaker
  theory predicts H at every gauge beyond the evanescent near field.  Tolerance 5 %, on the mean zero-crossing
  height at x = 1.5, 2.5 and 3.5 m (>= 1.5 depth from the piston) after the ramp (t > T + x/cg) and before the
  wall reflection returns (t < (2·10.5 − x)/cg), cg = 1.81 m/s.  Waveorder 1 (the first-order theory that is
  tested): a second harmonic b cos(2θ + ψ) changes the crest-to-trough height of a cos θ by 4b² sin²ψ / a only;
  the Stokes bound harmonic has ψ = 0, and the free one of first-order generation (Madsen's amplitude:
  b ≈ 2.3 mm here) changes H by at most 0.3 %, so Madsen's correction is not needed for this check.
* second order: Madsen (1971), on the coarser ``CaseWavesPiston2D_Def.xml`` (depth 0.25 m, dp 0.015 m).
* AWAS: the height of the wave that the paddle sends back towards the wall once the wall-reflected train has
  reached it, separated from the waves travelling towards the paddle at three gauges (Mansard & Funke 1980),
  with AWAS on is at most half of that with AWAS off (where the paddle reflects everything).
"""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.sph.config import BoundaryDensity

from . import flume

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def piston():
    return flume.piston_flume_run(wall_density=int(BoundaryDensity.EXTRAPOLATED))


@pytest.fixture(scope="module")
def order1():
    return flume.flume_run(1)


@pytest.fixture(scope="module")
def order2():
    return flume.flume_run(2)


def test_first_order_height_within_5_percent(piston):
    """Zero-crossing wave heights after the ramp, before the wall reflection returns: within 5 % of H."""
    assert piston["fluid_behind_paddle"] == 0  # the two-layer-or-more walls keep the fluid in
    for x, r in piston["heights"].items():
        assert len(r["heights"]) >= 2, (x, r)
        assert r["mean_height"] == pytest.approx(flume.P_HEIGHT, rel=0.05), (x, r)
        assert np.mean(r["periods"]) == pytest.approx(flume.P_PERIOD, rel=0.02), (x, r)


def test_second_order_suppresses_free_harmonic(order1, order2):
    """The free second harmonic (wavenumber k₂ of 2ω) is much smaller with waveorder 2 (Madsen) than with 1."""
    ratio = order2["free2"] / order1["free2"]
    assert ratio < 0.5, (order1["free2"], order2["free2"])
    # the bound harmonic is the Stokes one in both cases (within the resolution of a coarse flume)
    assert order2["bound2"] == pytest.approx(order2["bound2_theory"], rel=0.5)


def test_awas_halves_reflection():
    """Wall flume: the wave re-reflected by the paddle towards the wall, once the wall-reflected train has reached
    it, is at least halved by AWAS (direction-separated height at the generated frequency)."""
    off = flume.wall_run(False)
    on = flume.wall_run(True)
    ratio = on["paddle_reflection_h"] / off["paddle_reflection_h"]
    assert ratio <= 0.5, (off["paddle_reflection_h"], on["paddle_reflection_h"])


def test_damping_zone_reflects_under_5_percent():
    """Flat flume closed by a wall (x = 4.5 m): with DualSPHysics' usual damping zone (one wavelength, redumax 10)
    in front of the wall the reflection coefficient |R|/|I| (Mansard & Funke at three gauges, t = 7-13 s) is
    below 5 %; with the plain wall the same separation finds the wall's reflection (above 50 %). Measured (dp 0.02,
    12 min per run on one thread): 1.04 % damped, 86.7 % plain; incident height 0.035 m (H = 0.04 m: the coarse
    resolution, H = 2 dp, loses 12 %)."""
    damped = flume.damping_run(True)
    plain = flume.damping_run(False)
    assert damped["reflection"] < 0.05, damped["reflection"]
    assert plain["reflection"] > 0.5, plain["reflection"]
    assert damped["incident_h"] == pytest.approx(flume.HEIGHT, rel=0.25), damped["incident_h"]
