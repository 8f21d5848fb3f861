"""Irregular waves: the generated series match the target JONSWAP / PM spectrum (Hm0, Tp), reproducibly."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sphlink.case.model import Located
from sphlink.waves import spectra, theory
from sphlink.waves.generation import SpectrumPaddle
from sphlink.waves.paddles import PaddleDef, SpectrumDef


def _paddle(kind="piston_spectrum", spectrum="jonswap", disc="stretched", waves=50, seed=2, **kw) -> PaddleDef:
    sp = SpectrumDef(spectrum=spectrum, discretization=disc, waves=waves, randomseed=seed,
                     **{k: kw.pop(k) for k in ("peakcoef", "serieini", "autofit", "ramptime") if k in kw})
    base = dict(kind=kind, mkbound=10, depth=0.5, height=0.08, period=1.6, where=Located("x", 1, "mkbound"),
                spectrum=sp)
    if kind.startswith("flap"):
        base.update(axis0=(0.0, 0.0, 0.0), axis1=(0.0, 1.0, 0.0))
    base.update(kw)
    return PaddleDef(**base)


def test_goda_normalisation_close_to_hs():
    # Goda's (1988) β_J: Hm0 of the continuous spectrum ≈ Hs within ~4 % for γ in [1, 7]
    f = np.linspace(0.05, 20.0, 200000)
    for gamma in (1.0, 3.3, 7.0):
        s = spectra.spectrum_density(f, 1.0, 1.0, "jonswap", gamma)
        assert 4 * math.sqrt(np.trapezoid(s, f)) == pytest.approx(1.0, rel=0.04)
    pm = spectra.spectrum_density(f, 1.0, 1.0, "pierson-moskowitz")
    assert 4 * math.sqrt(np.trapezoid(pm, f)) == pytest.approx(1.0, rel=1e-3)  # 5/16 exactly gives m0 = Hs²/16
    assert f[np.argmax(pm)] == pytest.approx(1.0, rel=1e-3)


@pytest.mark.parametrize("disc", spectra.DISCRETIZATIONS)
@pytest.mark.parametrize(("spec", "gamma"), [("jonswap", 3.3), ("pierson-moskowitz", 1.0)])
def test_series_matches_target_spectrum(disc, spec, gamma):
    """Hm0 and Tp of the generated elevation and of the paddle motion (through H/S) within 5 % of the target."""
    p = _paddle(spectrum=spec, disc=disc, waves=100, peakcoef=gamma)
    law = SpectrumPaddle(p, 9.81)
    dt = 0.04
    t = np.arange(0.0, 600 * p.period, dt)
    eta = law.elevation(t, 0.0)
    f, s = spectra.spectral_moments(eta, dt, nseg=16)
    fmin, fmax = spectra.FMIN_FACTOR / p.period, spectra.FMAX_FACTOR / p.period
    assert spectra.significant_height(f, s, 0.8 * fmin, 1.2 * fmax) == pytest.approx(p.height, rel=0.05)
    ft = np.linspace(fmin, fmax, 4000)
    target = spectra.spectrum_density(ft, p.height, p.period, spec, gamma)
    tp_target = spectra.peak_period_from_series(ft, target)  # same (smoothed) estimator on both
    assert spectra.peak_period_from_series(f, s) == pytest.approx(tp_target, rel=0.05)
    # the peak period of the target-shaped spectrum fitted to the measured one
    assert spectra.fitted_peak_period(f, s, spec, gamma) == pytest.approx(p.period, rel=0.05)
    # paddle motion: each component's stroke is a_i/m1(k_i d); the spectrum of X, divided by (H/S)², is S(f)
    x, _ = law.motion(t)
    fx, sx = spectra.spectral_moments(x, dt, nseg=16)
    sel = (fx > 0.8 * fmin) & (fx < 1.2 * fmax)
    kd = np.array([theory.wavenumber(1 / fi, p.depth) * p.depth for fi in fx[sel]])
    s_eta = sx[sel] * theory.piston_transfer(kd) ** 2
    assert 4 * math.sqrt(np.trapezoid(s_eta, fx[sel])) == pytest.approx(p.height, rel=0.05)
    assert spectra.peak_period_from_series(fx[sel], s_eta) == pytest.approx(tp_target, rel=0.05)
    assert spectra.fitted_peak_period(fx[sel], s_eta, spec, gamma) == pytest.approx(p.period, rel=0.05)


def test_reproducible_for_a_seed():
    a = spectra.discretize(1.0, 8.0, seed=7, discretization="random")
    b = spectra.discretize(1.0, 8.0, seed=7, discretization="random")
    c = spectra.discretize(1.0, 8.0, seed=8, discretization="random")
    np.testing.assert_array_equal(a.phase, b.phase)
    np.testing.assert_array_equal(a.freq, b.freq)
    assert not np.allclose(a.phase, c.phase)
    assert a.hm0 == pytest.approx(1.0, rel=1e-12)
    law1, law2 = SpectrumPaddle(_paddle(seed=3), 9.81), SpectrumPaddle(_paddle(seed=3), 9.81)
    t = np.linspace(0, 30, 301)
    np.testing.assert_array_equal(law1.motion(t)[0], law2.motion(t)[0])


def test_discretisations_cover_the_range():
    for disc in spectra.DISCRETIZATIONS:
        c = spectra.discretize(1.0, 2.0, n=40, discretization=disc, seed=1)
        assert len(c.freq) == 40
        assert np.all(c.df > 0)
        assert c.df.sum() == pytest.approx((spectra.FMAX_FACTOR - spectra.FMIN_FACTOR) / 2.0, rel=1e-12)
        if disc in ("stretched", "cosstretched"):  # finest bins next to the peak
            i = int(np.argmin(np.abs(c.freq - 0.5)))
            assert c.df[i] <= c.df.min() * 1.0001 or c.df[i] < np.median(c.df)
    with pytest.raises(ValueError):
        spectra.discretize(1.0, 2.0, discretization="bogus")


def test_autofit_and_ramp():
    law = SpectrumPaddle(_paddle(serieini=5.0, autofit=True, ramptime=3.0), 9.81)
    assert law.t0 >= 5.0
    x0, v0 = law.series(np.zeros(1))
    assert abs(x0[0]) < 1e-9 and v0[0] > 0  # starts at an up-crossing
    x, v = law.motion(np.array([0.0, 1.0, 10.0]))
    assert x[0] == 0.0 and v[0] == 0.0
    # numerical derivative of X matches the returned velocity (ramp included)
    t = np.linspace(0.5, 8.0, 2000)
    xs, vs = law.motion(t)
    ok = np.abs(t - 3.0) > 0.02  # the linear ramp has a kink in velocity at its end
    ok[:5] = ok[-5:] = False
    np.testing.assert_allclose(np.gradient(xs, t)[ok], vs[ok], atol=2e-3 * np.abs(vs).max())
