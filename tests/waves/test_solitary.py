"""``<piston_solitary>``: reading (defaults, several waves, located errors), the paddle laws, the provider."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from sphlink.case import load_case
from sphlink.errors import CaseError
from sphlink.motion import CaseMotion
from sphlink.waves import theory
from sphlink.waves.generation import SolitaryPaddle, paddle_law
from sphlink.waves.provider import WaveMotion, wave_paddles_of

CASE = Path(__file__).resolve().parents[1] / "data" / "waves_solitary" / "CaseSolitary2D_Def.xml"
G = 9.81

THREE = """<piston_solitary>
                    <mkbound value="10" comment="Mk-Bound of selected particles" />
                    <theory value="1" />
                    <start value="0.5" />
                    <depth value="0.14" />
                    <pistondir x="2" y="0" z="0" />
                    <durationcoef value="1" />
                    <waveheight value="0.05" />
                    <waves value="3" />
                    <startcoef2 value="0.8" />
                    <durationcoef2 value="1.1" />
                    <waveheight2 value="0.07" />
                    <_startcoef3 value="0.1" comment="an underscore comments an element out" />
                    <waveheight3 value="0.05" />
                    <savemotion xpos="10" />
                    <savemotion time="16" timedt="0.02" xpos="18" />
                </piston_solitary>"""

MINIMAL = """<piston_solitary>
                    <mkbound value="10" />
                    <depth value="0.15" />
                    <waveheight value="0.03" />
                </piston_solitary>"""


def _case(tmp_path: Path, block: str, name: str = "Sol") -> Path:
    text, n = re.subn(r"<piston_solitary>.*?</piston_solitary>", block, CASE.read_text(), count=1, flags=re.S)
    assert n == 1
    p = tmp_path / f"{name}_Def.xml"
    p.write_text(text)
    return p


def _paddle(tmp_path: Path, block: str):
    (p,) = wave_paddles_of(load_case(_case(tmp_path, block)))
    return p


def _line_of(block: str, needle: str, path: Path) -> int:
    for i, line in enumerate(path.read_text().splitlines(), 1):
        if needle in line:
            return i
    raise AssertionError(needle)


# ------------------------------------------------------------------------------------------------------ reading
def test_defaults(tmp_path):
    p = _paddle(tmp_path, MINIMAL)
    assert p.kind == "piston_solitary" and p.is_solitary and not p.is_spectrum and not p.is_flap
    assert (p.mkbound, p.depth, p.height, p.start, p.duration, p.direction) == (10, 0.15, 0.03, 0.0, 0.0,
                                                                                 (1.0, 0.0, 0.0))
    assert p.solitary.theory == 2
    (w,) = p.solitary.waves
    assert (w.height, w.durationcoef, w.startcoef) == (0.03, 1.0, 1.0)
    assert p.period == pytest.approx(theory.solitary_duration(2, 0.03, 0.15, 9.81), rel=1e-12)
    assert p.savemotion == ()


def test_several_waves_inherit(tmp_path):
    p = _paddle(tmp_path, THREE)
    sd = p.solitary
    assert sd.theory == 1 and p.start == 0.5 and p.direction == (1.0, 0.0, 0.0)
    assert [(w.height, w.durationcoef, w.startcoef) for w in sd.waves] == [(0.05, 1.0, 1.0), (0.07, 1.1, 0.8),
                                                                          (0.05, 1.1, 0.8)]
    s0, s1 = p.savemotion
    assert (s0.xpos, s0.time, s0.timedt) == (10.0, None, None)
    assert (s1.xpos, s1.time, s1.timedt) == (18.0, 16.0, 0.02)


def test_extra_indexed_elements_warn(tmp_path):
    block = MINIMAL.replace("<depth", '<waveheight2 value="0.02" />\n<depth')
    case = load_case(_case(tmp_path, block))
    (p,) = wave_paddles_of(case)
    assert len(p.solitary.waves) == 1
    assert any("waveheight2" in w and "ignored" in w for w in case.warnings)


@pytest.mark.parametrize("old, new, words", [
    ('<waves value="3" />', '<waves value="0" />', "waves 0 must be >= 1"),
    ('<waveheight value="0.05" />', '<waveheight value="-0.05" />', "must be > 0"),
    ('<waveheight2 value="0.07" />', '<waveheight2 value="0.2" />', "below the water depth"),
    ('<theory value="1" />', '<theory value="4" />', "theory 4 must be 1 (Rayleigh), 2 (Boussinesq) or 3 (KdV)"),
    ('<startcoef2 value="0.8" />', '<startcoef2 value="0" />', "must be > 0"),
    ('<durationcoef2 value="1.1" />', '<durationcoef2 value="1.1" />\n<waveperiod value="1" />',
     "unknown element inside <piston_solitary>"),
    ('<durationcoef2 value="1.1" />', '<durationcoef2 value="1.1" />\n<wavehieght2 value="1" />',
     "did you mean <waveheight2>"),
    ('<startcoef2 value="0.8" />', '<startcoef2 value="0.8" />\n<startcoef2 value="0.9" />', "only once"),
    ('<durationcoef2 value="1.1" />', '<durationcoef2 value="1.1" />\n<awas_zsurf><swl value="0.14" /></awas_zsurf>',
     "not supported with solitary waves"),
])
def test_bad_values_are_located(tmp_path, old, new, words):
    assert old in THREE
    block = THREE.replace(old, new, 1)
    path = _case(tmp_path, block)
    with pytest.raises(CaseError) as ei:
        load_case(path)
    e = ei.value
    assert words in str(e)
    needle = new.splitlines()[-1]
    assert e.line == _line_of(block, needle.split(" ")[0] + " " + needle.split(" ")[1], path), str(e)


def test_missing_depth_is_located(tmp_path):
    path = _case(tmp_path, MINIMAL.replace('<depth value="0.15" />', ""))
    with pytest.raises(CaseError, match=r"missing required element <depth>") as ei:
        load_case(path)
    assert ei.value.line == _line_of("", "<piston_solitary>", path)


def test_plain_solitary_element_still_rejected(tmp_path):
    text = CASE.read_text().replace("<piston_solitary>", "<solitary>").replace("</piston_solitary>", "</solitary>")
    p = tmp_path / "S_Def.xml"
    p.write_text(text)
    with pytest.raises(CaseError, match="not supported"):
        load_case(p)


# ------------------------------------------------------------------------------------------------------- laws
def _law(tmp_path, block=MINIMAL) -> SolitaryPaddle:
    law = paddle_law(_paddle(tmp_path, block), G)
    assert isinstance(law, SolitaryPaddle)
    return law


def test_boussinesq_trajectory(tmp_path):
    law = _law(tmp_path)
    h, d = 0.03, 0.15
    k, c = math.sqrt(3 * h / (4 * d ** 3)), math.sqrt(G * (d + h))
    T = 2 * (3.8 + h / d) / (k * c)
    assert law.period == pytest.approx(T, rel=1e-12) and law.omega_ref == pytest.approx(2 * math.pi / T, rel=1e-12)
    t = np.linspace(-0.2, T + 0.5, 6001)
    x, v = law.motion(t)
    assert x[0] == 0.0 and v[0] == 0.0 and x[t <= 0].max() == 0.0
    stroke = math.sqrt(16 * h * d / 3)
    after = t >= T
    assert np.all(v[after] == 0.0) and np.ptp(x[after]) == 0.0
    assert x[-1] == pytest.approx(stroke, rel=0.01)
    assert np.all(np.diff(x) >= 0)  # monotone
    # starts (nearly) at rest: Goring's duration truncates the sech² tail at 0.25 % of the peak velocity
    assert np.abs(v[(t > 0) & (t < 0.05)]).max() < 5e-3 * v.max()
    # the paddle moves with the fluid: dX/dt = c η(X, t)/(d + η(X, t)), η the theoretical wave at the paddle
    moving = (t > 0) & (t < T)
    eta = np.array([law.elevation(ti, xi)[0] for ti, xi in zip(t[moving], x[moving], strict=True)])
    np.testing.assert_allclose(v[moving], c * eta / (d + eta), rtol=0, atol=1e-6)
    # the velocity is the derivative of the displacement
    np.testing.assert_allclose(np.gradient(x, t)[moving][2:-2], v[moving][2:-2], atol=2e-3 * v.max())
    # the crest leaves the paddle at mid-duration, at the maximum paddle velocity
    assert t[int(np.argmax(v))] == pytest.approx(T / 2, abs=2 * (t[1] - t[0]))
    assert v.max() == pytest.approx(c * h / (d + h), rel=1e-6)
    assert law.elevation(T / 2, law.crest_x[0])[0] == pytest.approx(h, rel=1e-12)


def test_crest_travels_at_the_celerity(tmp_path):
    law = _law(tmp_path)
    c = math.sqrt(G * 0.18)
    t = np.linspace(0, 4, 40001)
    tc = [t[int(np.argmax(law.elevation(t, x)))] for x in (0.5, 1.5)]
    assert 1.0 / (tc[1] - tc[0]) == pytest.approx(c, rel=1e-3)


@pytest.mark.parametrize("th", [1, 2, 3])
def test_theories(tmp_path, th):
    h, d = 0.03, 0.15
    law = _law(tmp_path, MINIMAL.replace("<depth", f'<theory value="{th}" />\n<depth'))
    k, c = theory.solitary_wavenumber_celerity(th, h, d, G)
    t = np.linspace(0, law.period, 4001)
    x, v = law.motion(t)
    assert np.all(np.diff(x) >= 0)
    assert x[-1] == pytest.approx(theory.solitary_stroke(th, h, d, G), rel=0.01)
    eta = np.array([law.elevation(ti, xi)[0] for ti, xi in zip(t[1:-1], x[1:-1], strict=True)])
    u = c * eta / (d + eta) if th < 3 else math.sqrt(G / d) * eta
    np.testing.assert_allclose(v[1:-1], u, rtol=0, atol=1e-6)
    np.testing.assert_allclose(np.gradient(x, t)[2:-2], v[2:-2], atol=2e-3 * v.max())


def test_theories_differ_as_expected():
    h, d = 0.03, 0.15
    (k1, c1), (k2, c2), (k3, c3) = (theory.solitary_wavenumber_celerity(i, h, d, G) for i in (1, 2, 3))
    assert k1 == pytest.approx(k2 * math.sqrt(d / (d + h)), rel=1e-12) and c1 == c2  # Rayleigh: a wider wave
    assert k3 == k2 and c3 == pytest.approx(math.sqrt(G * d) * (1 + h / (2 * d)), rel=1e-12)
    assert c3 > c2  # 1.1 vs √1.2 = 1.095 (× √(gd))
    s1, s2, s3 = (theory.solitary_stroke(i, h, d, G) for i in (1, 2, 3))
    assert s2 == pytest.approx(math.sqrt(16 * h * d / 3), rel=1e-12)
    assert s1 == pytest.approx(math.sqrt(16 * h * (d + h) / 3), rel=1e-12)
    gam = (h / d) / (1 + h / (2 * d))
    q = math.sqrt(gam / (1 - gam))
    assert s3 == pytest.approx(2 * q * math.atan(q) / k3, rel=1e-12) and s3 > s2
    # longer motion for the wider Rayleigh wave
    assert theory.solitary_duration(1, h, d, G) > theory.solitary_duration(2, h, d, G)


def test_phase_solver_is_exact():
    for th in (1, 2, 3):
        a = np.linspace(-40, 40, 2001)
        sol = theory.solitary_phase(th, a, 0.08, 0.1)  # H/d = 0.8: a strongly nonlinear offset
        np.testing.assert_allclose(sol + theory.solitary_offset(th, sol, 0.08, 0.1), a, rtol=0, atol=1e-12)


def test_two_waves_start_at_the_right_times(tmp_path):
    law = _law(tmp_path, THREE)
    d = 0.14
    T = [theory.solitary_duration(1, h, d, G, dc) for h, dc in ((0.05, 1.0), (0.07, 1.1), (0.05, 1.1))]
    s = [0.5, 0.5 + 0.8 * T[0]]
    s.append(s[1] + 0.8 * T[1])
    np.testing.assert_allclose(law.starts + 0.5, s, rtol=1e-12)
    np.testing.assert_allclose(law.durations, T, rtol=1e-12)
    assert law.period == pytest.approx(T[0], rel=1e-12)
    t = np.linspace(0, s[2] + T[2] + 1, 20001)
    x, v = law.motion(t)
    assert np.all(np.diff(x) >= 0)
    strokes = [theory.solitary_stroke(1, h, d, G) for h in (0.05, 0.07, 0.05)]
    assert x[-1] == pytest.approx(sum(strokes), rel=0.01)
    assert np.all(v[t <= 0.5] == 0.0) and np.all(v[t >= s[2] + T[2]] == 0.0)
    # the second motion begins at s[1]: before it, only the first one (its velocity is c η₁/(d + η₁))
    one = paddle_law(_paddle(tmp_path, MINIMAL.replace('<depth value="0.15" />',
                                                      '<depth value="0.14" /><theory value="1" />'
                                                      '<start value="0.5" />').replace("0.03", "0.05")), G)
    before = t < s[1]
    np.testing.assert_allclose(x[before], one.motion(t[before])[0], atol=1e-15)
    just_after = (t > s[1]) & (t < s[1] + 0.3)
    assert np.all(x[just_after] - one.motion(t[just_after])[0] > 0)
    # three crests in the theoretical elevation far away, heights 0.05, 0.07, 0.05
    tt = np.linspace(0, 30, 60001)
    eta = law.elevation(tt, 10.0)
    peaks = [i for i in range(1, len(tt) - 1) if eta[i] > eta[i - 1] and eta[i] >= eta[i + 1] and eta[i] > 0.01]
    assert len(peaks) == 3
    np.testing.assert_allclose(eta[peaks], [0.05, 0.07, 0.05], rtol=0.02)


def test_savemotion_csv(tmp_path):
    case = load_case(_case(tmp_path, THREE))
    wm = WaveMotion(wave_paddles_of(case), case.mkconfig.mk_of_bound, CaseMotion(case), G)
    f0, f1 = wm.write_initial(tmp_path, 9.0, 0.1)
    head = f1.read_text().splitlines()[1].split(",")
    assert head == ["time", "displacement", "velocity", "elevation", "velx", "velz"]
    d0 = np.loadtxt(f0, delimiter=",", skiprows=2)
    d1 = np.loadtxt(f1, delimiter=",", skiprows=2)
    assert len(d0) == 91 and d0[0, 0] == 0.5 and d0[-1, 0] == pytest.approx(9.5)  # TimeMax every TimeOut
    assert len(d1) == 801 and d1[1, 0] - d1[0, 0] == pytest.approx(0.02)
    assert d1[:, 3].max() == pytest.approx(0.07, rel=0.01)
    assert np.all(d1[:, 5] == 0.0) and d1[:, 4].max() > 0


def test_provider_moves_solitary_piston(tmp_path):
    case = load_case(CASE)
    (p,) = wave_paddles_of(case)
    wm = WaveMotion((p,), case.mkconfig.mk_of_bound, CaseMotion(case), G)
    law = paddle_law(p, G)
    t, total = 0.0, np.eye(4)
    while t < 3.0:
        ((_, m),) = wm.transforms(t, 2e-3)
        total = m @ total
        t += 2e-3
    assert total[0, 3] == pytest.approx(float(law.motion(t)[0][0]), abs=1e-12)
    assert total[0, 3] == pytest.approx(math.sqrt(16 * 0.03 * 0.15 / 3), rel=0.01)
