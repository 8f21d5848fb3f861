"""<wavepaddles>: reading, motion laws, the solver's motion provider, CSV outputs, AWAS control law."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from sphlink.case import load_case
from sphlink.motion import CaseMotion
from sphlink.waves import theory
from sphlink.waves.awas import Awas
from sphlink.waves.generation import FilePaddle, RegularPaddle, paddle_law
from sphlink.waves.provider import WaveMotion, wave_paddles_of

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "waves2d" / "CaseWavesPiston2D_Def.xml"

FLAP = """                <flap>
                    <mkbound value="10" />
                    <start value="0.5" />
                    <depth value="0.25" />
                    <variabledraft value="0.05" />
                    <flapaxis0 x="0" y="0" z="0.05" />
                    <flapaxis1 x="0" y="1" z="0.05" />
                    <waveheight value="0.03" />
                    <waveperiod value="1.2" />
                    <phase value="0.5" />
                    <ramp value="1" />
                    <savemotion periods="3" periodsteps="10" xpos="0.5" zpos="-0.1" />
                </flap>"""


def _variant(tmp_path: Path, name: str, old: str | None = None, new: str = "") -> Path:
    text = EXAMPLE.read_text()
    if old is not None:
        text, n = re.subn(old, new, text, count=1, flags=re.S)
        assert n == 1
    p = tmp_path / f"{name}_Def.xml"
    p.write_text(text)
    return p


@pytest.mark.needs_data
@pytest.mark.parametrize("name", ["CasePistonBeach_REG_Def.xml", "CasePistonDamping_REG_Def.xml"])
def test_reads_dualsphysics_examples(name, shared_examples):
    case = load_case(shared_examples / "main" / "09_WavesPiston" / name)
    (p,) = wave_paddles_of(case)
    assert (p.kind, p.mkbound, p.waveorder, p.depth, p.height, p.period, p.ramp) == ("piston", 10, 2, 0.66, 0.15,
                                                                                      2.0, 1.0)
    assert p.direction == (1.0, 0.0, 0.0) and p.phase == 0.0
    assert p.savemotion[0].periods == 20 and p.savemotion[0].periodsteps == 20
    assert p.savemotion[0].xpos == 6.0 and p.savemotion[0].zpos == -0.26
    assert case.special_block("wavepaddles").runs


def test_regular_piston_law():
    case = load_case(EXAMPLE)
    (p,) = wave_paddles_of(case)
    law = paddle_law(p, 9.81)
    assert isinstance(law, RegularPaddle)
    s = p.height / theory.piston_transfer(theory.wavenumber(p.period, p.depth) * p.depth)
    assert law.stroke == pytest.approx(s, rel=1e-12)
    t = np.linspace(0, 10 * p.period, 20001)
    x, v = law.motion(t)
    assert x[0] == 0.0 and v[0] == 0.0
    late = t > p.ramp * p.period
    assert x[late].max() == pytest.approx(s / 2, rel=1e-4)  # full stroke after the ramp
    assert x[t < 0.5 * p.period].max() < 0.3 * s
    np.testing.assert_allclose(np.gradient(x, t)[1:-1], v[1:-1], atol=1e-3 * np.abs(v).max())
    # the theoretical wave at the paddle is in phase with the paddle velocity (crest when pushing fastest)
    tt = np.array([10 * p.period])
    assert law.elevation(tt, 0.0)[0] == pytest.approx(p.height / 2, rel=1e-9)


def test_second_order_piston_adds_madsen_term():
    case1 = load_case(EXAMPLE)
    (p1,) = wave_paddles_of(case1)
    from dataclasses import replace

    p2 = replace(p1, waveorder=2, ramp=0.0)
    l1, l2 = RegularPaddle(replace(p1, ramp=0.0), 9.81), RegularPaddle(p2, 9.81)
    t = np.linspace(0, 3 * p1.period, 3001)
    diff = l2.motion(t)[0] - l1.motion(t)[0]
    a2 = theory.madsen_second_order(p1.height, p1.period, p1.depth)
    w = 2 * math.pi / p1.period
    np.testing.assert_allclose(diff, a2 * np.sin(2 * w * t), atol=1e-15)


def test_duration_and_start():
    from dataclasses import replace

    (p,) = wave_paddles_of(load_case(EXAMPLE))
    law = RegularPaddle(replace(p, start=1.0, duration=2.0), 9.81)
    x, v = law.motion(np.array([0.5, 1.0, 2.0, 3.5, 10.0]))
    assert x[0] == 0.0 and v[0] == 0.0 and v[3] == 0.0 and v[4] == 0.0
    assert x[3] == x[4] != 0.0  # stays where it stopped


def test_provider_moves_piston(tmp_path):
    case = load_case(EXAMPLE)
    (p,) = wave_paddles_of(case)
    wm = WaveMotion(wave_paddles_of(case), case.mkconfig.mk_of_bound, CaseMotion(case), 9.81)
    law = paddle_law(p, 9.81)
    t, total = 0.0, np.eye(4)
    for dt in [1e-3] * 500 + [2e-3] * 500:
        ((mk, m),) = wm.transforms(t, dt)
        assert mk.tolist() == [case.mkconfig.mk_of_bound(10)]
        total = m @ total
        t += dt
    assert total[0, 3] == pytest.approx(float(law.motion(t)[0][0]), abs=1e-12)
    np.testing.assert_allclose(total[:3, :3], np.eye(3))
    files = wm.write_initial(tmp_path, 9.0, 0.1)
    (f,) = files
    data = np.loadtxt(f, delimiter=",", skiprows=2)
    head = f.read_text().splitlines()[1].split(",")
    assert head == ["time", "displacement", "velocity", "elevation", "velx", "velz"]
    assert len(data) == 8 * 40 + 1  # periods=8, periodsteps=40
    assert np.abs(data[:, 3]).max() == pytest.approx(p.height / 2, rel=1e-3)


def test_flap_rotates_about_its_axis(tmp_path):
    path = _variant(tmp_path, "Flap", r" *<piston>\n.*?</piston>", FLAP)
    case = load_case(path)
    (p,) = wave_paddles_of(case)
    assert p.is_flap and p.hinge == 0.05 and p.phase == pytest.approx(0.5 * math.pi)
    law = paddle_law(p, 9.81)
    kd = theory.wavenumber(p.period, p.depth) * p.depth
    assert law.stroke == pytest.approx(p.height / theory.flap_transfer(kd, 0.05 / 0.25), rel=1e-12)
    wm = WaveMotion((p,), case.mkconfig.mk_of_bound, CaseMotion(case), 9.81)
    t, total = 0.0, np.eye(4)
    while t < 2.0:
        ((_, m),) = wm.transforms(t, 1e-3)
        total = m @ total
        t += 1e-3
    x = float(law.motion(t)[0][0])
    # a point at the still-water level on the flap face moves by the SWL displacement
    top = np.array([0.0, 0.0, 0.25, 1.0])
    moved = total @ top
    ang = math.atan(x / 0.2)
    assert moved[0] == pytest.approx(0.2 * math.sin(ang), rel=1e-9)
    assert moved[2] == pytest.approx(0.05 + 0.2 * math.cos(ang), rel=1e-9)
    hinge = total @ np.array([0.0, 0.0, 0.05, 1.0])
    np.testing.assert_allclose(hinge[:3], [0.0, 0.0, 0.05], atol=1e-12)
    (f,) = wm.write_initial(tmp_path, 5.0, 0.1)
    assert "angle_deg" in f.read_text().splitlines()[1]


def test_motion_from_file(tmp_path):
    t = np.linspace(0, 4, 401)
    x = 0.02 * np.sin(2 * math.pi * t / 1.4)
    eta = 0.01 * np.cos(2 * math.pi * t / 1.4) + 0.3
    np.savetxt(tmp_path / "Paddle.csv", np.column_stack([t, x, eta]), delimiter=";", header="time;x;eta")
    path = _variant(tmp_path, "File", r'<ramp value="2" comment="Periods of ramp" />',
                    '<usefiledata file="Paddle.csv" swlmod="0.3" />')
    (p,) = wave_paddles_of(load_case(path))
    law = paddle_law(p, 9.81)
    assert isinstance(law, FilePaddle)
    xs, vs = law.motion(np.array([0.0, 1.0, 2.055, 10.0]))
    np.testing.assert_allclose(xs[:3], np.interp([0.0, 1.0, 2.055], t, x), atol=1e-15)
    assert vs[0] == 0.0 and vs[3] == 0.0
    assert vs[2] == pytest.approx(0.02 * 2 * math.pi / 1.4 * math.cos(2 * math.pi * 2.055 / 1.4), rel=1e-3)
    assert law.elevation(np.array([1.0]), 0.0)[0] == pytest.approx(0.01 * math.cos(2 * math.pi / 1.4), abs=1e-4)


def test_awas_control_law():
    """ΔU = −(ω/m₁) η_R, rate-limited by limitace; zero before startawas."""
    from dataclasses import replace

    (p,) = wave_paddles_of(load_case(EXAMPLE))
    from sphlink.waves.paddles import AwasDef

    law = RegularPaddle(p, 9.81)
    a = Awas(AwasDef(startawas=3.0, swl=0.25, elevation=1, gaugex=(0.1, "m"), limitace=0.0), law,
             np.array([1.0, 0, 0]), np.zeros(3), h=0.02, dp=0.015, dim=2, massfluid=0.2, zlimits=(0, 0.5))
    assert a.step(1.0, 1e-3, 0.0) == 0.0
    t = 4.0
    target = float(law.elevation(t, 0.1, 1))
    dx = a.step(t, 1e-3, target + 0.01)
    gain = 2 * math.pi / p.period / law.m1
    assert dx == pytest.approx(-gain * 0.01 * 1e-3, rel=1e-12)
    b = Awas(AwasDef(startawas=3.0, swl=0.25, elevation=1, gaugex=(0.1, "m"), limitace=1.0), law,
             np.array([1.0, 0, 0]), np.zeros(3), h=0.02, dp=0.015, dim=2, massfluid=0.2, zlimits=(0, 0.5))
    b.step(t, 1e-3, target + 0.01)
    assert abs(b.u) == pytest.approx((2 * math.pi / p.period) ** 2 * law.stroke / 2 * 1e-3, rel=1e-12)
    assert replace(p, awas=None).awas is None


def test_awas_measures_a_flat_surface():
    (p,) = wave_paddles_of(load_case(EXAMPLE))
    from sphlink.waves.paddles import AwasDef

    dp = 0.01
    xs, zs = np.meshgrid(np.arange(0.0, 0.5, dp), np.arange(0.5 * dp, 0.3, dp))
    pos = np.column_stack([xs.ravel(), np.zeros(xs.size), zs.ravel()])
    n = len(pos)
    a = Awas(AwasDef(startawas=0.0, swl=0.3, gaugex=(0.2, "m")), RegularPaddle(p, 9.81), np.array([1.0, 0, 0]),
             np.zeros(3), h=1.2 * math.sqrt(2) * dp, dp=dp, dim=2, massfluid=0.1, zlimits=(0.0, 0.5))
    eta = a.measure(pos, np.full(n, 1000.0), np.full(n, 0.1), np.ones(n, bool), 0.0)
    assert abs(eta) < 0.6 * dp  # the Swl-gauge surface of particles up to 0.295 m: within a particle of 0.3 m


def test_simulation_runs_paddle_and_writes_csv(tmp_path):
    from sphlink.run import Simulation

    sim = Simulation(EXAMPLE, tmp_path / "out", tmax=0.02, tout=0.01, threads=1)
    assert isinstance(sim.solver.motion, WaveMotion)
    sim.run(progress=False)
    assert (tmp_path / "out" / "WavePaddle_mk10_motion0.csv").is_file()
    st = sim.solver.state
    mk = sim.case.mkconfig.mk_of_bound(10)
    sel = st.mk == mk
    x0 = sim.particles.pos[sim.particles.mk == mk][:, 0].max()
    law = paddle_law(wave_paddles_of(sim.case)[0], 9.81)
    assert st.pos[sel][:, 0].max() - x0 == pytest.approx(float(law.motion(sim.solver.time)[0][0]), abs=1e-9)


def _awas_for_phase_tests(**kw):
    from sphlink.waves.paddles import AwasDef

    (p,) = wave_paddles_of(load_case(EXAMPLE))  # T = 1.4 s, d = 0.25 m, ramp 2 T, no duration
    law = RegularPaddle(p, 9.81)
    a = Awas(AwasDef(startawas=3.0, swl=0.25, elevation=1, gaugex=(0.1, "m"), **kw), law, np.array([1.0, 0, 0]),
             np.zeros(3), h=0.02, dp=0.015, dim=2, massfluid=0.2, zlimits=(0, 0.5))
    return a, law, p


def test_awas_delays_the_gauge_signal_to_the_paddle_face():
    """A wave travelling towards the paddle passes the gauge x_g/c before the face: the correction velocity must
    be the ideal absorbing velocity at the face, −(ω/m₁) η_R(0, t), not −(ω/m₁) η_R(x_g, t) (phase lead k·x_g)."""
    a, law, p = _awas_for_phase_tests(limitace=0.0)
    w, k = 2 * math.pi / p.period, law.k
    amp, ph = 0.015, 0.7
    assert a.delay == pytest.approx(0.1 * k / w, rel=1e-12) and a.measure_from < a.start
    dt = 1e-3
    ts = np.arange(0.0, 8.0, dt)
    us = []
    for t in ts:
        eta_r_gauge = amp * math.cos(w * t + k * 0.1 + ph)  # towards −x: η_R(x, t) = a cos(ωt + kx + φ)
        a.step(t, dt, float(np.ravel(law.elevation(t, 0.1, 1))[0]) + eta_r_gauge)
        us.append(a.u)
    us = np.array(us)
    late = ts > 4.0
    ideal = -a.gain * amp * np.cos(w * ts + ph)
    amp_u = a.gain * amp
    assert np.max(np.abs(us[late] - ideal[late])) < 2e-3 * amp_u
    assert np.all(us[ts < a.start] == 0.0)
    # the gauge's own signal leads by k·x_g = 0.31 rad: an error of 2 sin(k x_g / 2) = 31 % of the amplitude
    lead = -a.gain * amp * np.cos(w * ts + k * 0.1 + ph)
    assert np.max(np.abs(lead[late] - ideal[late])) > 0.3 * amp_u
    rows = [a.last]
    assert rows[-1].eta_reflected == pytest.approx(amp * math.cos(w * ts[-1] + k * 0.1 + ph), abs=1e-12)
    assert rows[-1].eta_reflected_paddle == pytest.approx(amp * math.cos(w * ts[-1] + ph), abs=1e-5 * amp)


@pytest.mark.parametrize("delay", [True, False])
def test_awas_closed_loop_absorbs_with_the_delay(delay):
    """Linear, non-dispersive model of the water between the face and the gauge: an incoming wave η_in(0, t)
    (amplitude ramped in after startawas), the face reflecting it as a wall plus radiating (m₁/ω) U_c, both
    reaching the gauge x_g/c later.  The outgoing error at the face, e = η_in + (m₁/ω) U_c, vanishes with the
    delay; with the gauge signal used directly it is tan(k x_g / 2) of the incoming wave."""
    a, law, p = _awas_for_phase_tests(limitace=0.0)
    if not delay:
        a.delay = 0.0
    w, k, tau = 2 * math.pi / p.period, law.k, a.delay if delay else 0.1 * law.k / (2 * math.pi / p.period)
    amp = 0.02

    def eta_in(t):  # incoming at the face, smoothly ramped in from t = 4 s over 2 periods
        r = np.clip((np.asarray(t) - 4.0) / (2 * p.period), 0.0, 1.0)
        return amp * r * r * (3 - 2 * r) * np.cos(w * np.asarray(t) + 0.3)

    dt = 5e-4
    ts = np.arange(0.0, 14.0, dt)
    uc = np.zeros_like(ts)
    for i, t in enumerate(ts):
        j, f = divmod((t - tau) / dt, 1.0)  # U_c at t − τ, interpolated in the uniform history
        u_past = uc[int(j)] + f * (uc[int(j) + 1] - uc[int(j)]) if j >= 0 else 0.0
        eta_m = float(np.ravel(law.elevation(t, 0.1, 1))[0]) + eta_in(t + tau) + eta_in(t - tau) + law.m1 / w * u_past
        a.step(t, dt, eta_m)
        uc[i] = a.u
    e = eta_in(ts) + law.m1 / w * uc
    late = ts > 10.0
    if delay:
        assert np.max(np.abs(e[late])) < 0.01 * amp
    else:
        assert np.max(np.abs(e[late])) == pytest.approx(math.tan(k * 0.1 / 2) * amp, rel=0.05)


def test_awas_rate_limit_does_not_accumulate_the_drift_correction():
    """The drift correction is added to the rate-limited absorption velocity; it must not be re-added at every
    clipped step (that accelerated the paddle at drift/Δt, far beyond limitace·ω²S/2)."""
    a, law, p = _awas_for_phase_tests(limitace=2.0, correction=(1.8, 1.0, 3.0))
    dt = 1.7e-4
    lim = 2.0 * a.ace_max * dt
    a.x = 0.8 * 1.8 * a.stroke_half  # a correction displacement already accumulated
    t = 4.0
    us = []
    for i in range(2000):  # a large reflected wave: the absorption velocity is clipped at every step
        ti = t + i * dt
        a.step(ti, dt, float(np.ravel(law.elevation(ti, 0.1, 1))[0]) + 0.03)
        us.append(a.u)
    du = np.diff(us)
    assert np.max(np.abs(du)) <= lim * 1.01
    assert a.u_abs == pytest.approx(max(-a.gain * 0.03, -2000 * lim), rel=1e-9)
    assert a.u == pytest.approx(a.u_abs - a.drift_velocity(), rel=1e-3)
