"""The MuJoCo engine without fluid: links against analytic solutions and conservation laws.

References: linear oscillator period 2π√(m/k) and decay rate c/(2m); the Coulomb-damped oscillator loses
4·Fc/k of amplitude per cycle and sticks once |x| ≤ Fc/k (Den Hartog 1931, Trans. ASME 53, 107); compound
pendulum period 2π√(I_O/(m g L)) for small amplitude.
"""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.case.model import VelocitySeries
from sphlink.multibody.interface import BodyLoads, Engine, quat_to_matrix
from sphlink.multibody.mujoco import MujocoEngine, MultibodyModelError
from sphlink.multibody.system import Body, Link, MultibodySystem, ScalarSeries

G = np.array([0.0, 0.0, -9.81])
K = ScalarSeries.constant


def body(name="b", mass=2.0, center=(0.0, 0.0, 0.0), inertia=(0.1, 0.1, 0.1), tdof=(1, 1, 1), rdof=(1, 1, 1),
         v0=(0, 0, 0), w0=(0, 0, 0), kind="floating", **kw) -> Body:
    inertia = np.diag(inertia) if np.ndim(inertia) == 1 else np.asarray(inertia, float)
    return Body(name=name, mkbound=0, mk=10, kind=kind, mass=mass, center=np.array(center, float),
                inertia=inertia, translation_dof=np.array(tdof, bool), rotation_dof=np.array(rdof, bool),
                linearvelini=np.array(v0, float), angularvelini=np.array(w0, float), **kw)


def anchor(center=(0.0, 0.0, 0.0), name="ground") -> Body:
    return body(name=name, mass=0.0, center=center, kind="fixed")


def make(bodies, links=(), is2d=False, ftpause=0.0, integrator="RK4") -> MujocoEngine:
    e = MujocoEngine(integrator)
    e.configure(MultibodySystem(bodies=tuple(bodies), gravity=G, is2d=is2d, ftpause=ftpause, links=tuple(links)))
    return e


def run(e: MujocoEngine, t_end: float, dt: float, gravity=G, record=None):
    """Advance with gravity loads (committed steps); return times and the list of recorded values."""
    masses = np.array([b.mass for b in e.system.floating])
    loads = BodyLoads(force=masses[:, None] * np.asarray(gravity)[None, :], torque=np.zeros((len(masses), 3)))
    ts, rec = [], []
    t = 0.0
    for _ in range(int(round(t_end / dt))):
        e.advance(t, dt, loads, commit=True)
        t += dt
        ts.append(t)
        if record is not None:
            rec.append(record(e))
    return np.array(ts), rec


def crossings(t, x):
    """Times of the upward zero crossings of x(t) (linear interpolation)."""
    i = np.nonzero((x[:-1] < 0) & (x[1:] >= 0))[0]
    return t[i] - x[i] * (t[i + 1] - t[i]) / (x[i + 1] - x[i])


def test_is_an_engine():
    assert isinstance(MujocoEngine(), Engine)


def test_ballistic_free_body():
    e = make([body(center=(0.1, 0.2, 0.3), v0=(1.0, 0.5, 2.0), inertia=(1.0, 2.0, 3.0))])
    run(e, 1.0, 1e-3)
    s = e.state()
    x0, v0 = np.array([0.1, 0.2, 0.3]), np.array([1.0, 0.5, 2.0])
    np.testing.assert_allclose(s.center[0], x0 + v0 + 0.5 * G, atol=1e-10)
    np.testing.assert_allclose(s.vel[0], v0 + G, atol=1e-10)


def test_torque_free_asymmetric_body_conserves_angular_momentum_and_energy():
    inertia = np.array([[3.0, 0.3, -0.1], [0.3, 4.0, 0.2], [-0.1, 0.2, 5.0]])
    e = make([body(inertia=inertia, w0=(0.4, 2.0, 0.3))])

    def momenta(eng):
        s = eng.state()
        r = quat_to_matrix(s.quat[0])
        iw = r @ inertia @ r.T
        return iw @ s.omega[0], 0.5 * s.omega[0] @ iw @ s.omega[0]

    l0, e0 = momenta(e)
    zero = BodyLoads.zeros(1)
    for k in range(10_000):
        e.advance(k * 1e-3, 1e-3, zero, commit=True)
    l1, e1 = momenta(e)
    assert np.linalg.norm(l1 - l0) / np.linalg.norm(l0) < 1e-6
    assert abs(e1 - e0) / e0 < 1e-6


def test_dof_masks_keep_locked_coordinates_exactly():
    e = make([body(center=(0.3, 0.2, 1.0), tdof=(0, 0, 1), rdof=(0, 0, 0), v0=(0, 0, 1.0))])
    zero = np.zeros((1, 3))
    loads = BodyLoads(force=np.array([[5.0, -3.0, -19.62]]), torque=np.array([[1.0, 2.0, 3.0]]))
    for k in range(200):
        e.advance(k * 1e-3, 1e-3, loads, commit=True)
    s = e.state()
    assert s.center[0, 0] == 0.3 and s.center[0, 1] == 0.2
    np.testing.assert_array_equal(s.quat[0], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(s.omega, zero)
    assert s.center[0, 2] == pytest.approx(1.0 + 0.2 - 0.5 * 9.81 * 0.04 + 0.5 * 5.0 * 0.0 * 0.04, rel=1e-9)


def test_spring_mass_period_and_damped_decay():
    m, k, c, L0 = 2.0, 200.0, 1.0, 0.5
    spring = Link("linearspring", "spring", body1=1, body2=0, point=np.array([0.0, 0.0, -0.7]),
                  point2=np.array([0.0, 0.0, 0.0]), stiffness=K(k), damping=K(c), rest_length=L0)
    e = make([anchor(), body(mass=m, center=(0, 0, -0.7), tdof=(0, 0, 1), rdof=(0, 0, 0))], [spring])
    z_eq = -L0 - m * 9.81 / k
    t, z = run(e, 6.0, 1e-3, record=lambda eng: eng.state().center[0, 2] - z_eq)
    z = np.array(z)
    wd = np.sqrt(k / m - (c / (2 * m)) ** 2)
    period = np.diff(crossings(t, z)).mean()
    assert period == pytest.approx(2 * np.pi / wd, rel=1e-2)
    peaks = [z[i] for i in range(1, len(z) - 1) if z[i] > z[i - 1] and z[i] >= z[i + 1] and z[i] > 0]
    rate = -np.polyfit(np.arange(len(peaks)) * period, np.log(peaks), 1)[0]
    assert rate == pytest.approx(c / (2 * m), rel=2e-2)
    # the reported spring force is -k(L - L0) - c dL/dt along the spring
    rep = e.report()
    p1, p2 = e.link_points(e.system.links[0])
    length = np.linalg.norm(p1 - p2)
    v = e.state().vel[0, 2]
    expected = -k * (length - L0) - c * (-v)  # L = -z: dL/dt = -vz
    assert rep["link_force"][0, 2] == pytest.approx(-expected, rel=1e-6)  # along +z from p2 to p1 is -u


def test_coulomb_oscillator_loses_4fc_over_k_per_cycle_and_sticks():
    m, k, fc, x0 = 1.0, 100.0, 2.0, 0.3
    spring = Link("linearspring", "spring", body1=1, body2=0, point=np.array([x0, 0, 0]), point2=np.array([-1.0, 0, 0]),
                  stiffness=K(k), damping=K(0.0), rest_length=1.0)
    damper = Link("coulombdamping", "damper", body1=1, body2=0, point=np.array([x0, 0, 0]),
                  point2=np.array([-2.0, 0, 0]), coulomb_force=fc, rest_length=2.0)
    e = make([anchor(), body(mass=m, center=(x0, 0, 0), tdof=(1, 0, 0), rdof=(0, 0, 0))], [spring, damper])
    t, x = run(e, 3.0, 1e-4, gravity=np.zeros(3), record=lambda eng: eng.state().center[0, 0])
    x = np.array(x)
    peaks = [x[i] for i in range(1, len(x) - 1) if x[i] > x[i - 1] and x[i] >= x[i + 1] and x[i] > 0.05]
    drops = -np.diff([x0] + peaks)
    assert len(peaks) >= 2
    np.testing.assert_allclose(drops, 4 * fc / k, rtol=2e-2)
    # it ends at rest inside the stick band and stays there
    assert abs(x[-1]) <= fc / k * (1 + 1e-3)
    assert np.ptp(x[-2000:]) < 1e-6


def test_hinge_pendulum_small_amplitude_period():
    m, L, ic = 1.5, 0.8, 0.01
    hinge = Link("hinge", "hinge", body1=0, point=np.array([0.0, 0, 0]), axis=np.array([0.0, 1, 0]),
                 stiffness=K(0.0), damping=K(0.0))
    theta0 = 0.02
    c = (L * np.sin(theta0), 0, -L * np.cos(theta0))
    e = make([body(mass=m, center=c, inertia=(ic, ic, ic))], [hinge])
    t, x = run(e, 6.0, 1e-3, record=lambda eng: eng.state().center[0, 0])
    period = np.diff(crossings(t, np.array(x))).mean()
    expected = 2 * np.pi * np.sqrt((ic + m * L * L) / (m * 9.81 * L))
    assert period == pytest.approx(expected, rel=1e-3 * 10)


def test_spherical_pendulum_conserves_energy():
    m, L = 1.0, 1.0
    sph = Link("spheric", "ball", body1=0, point=np.array([0.0, 0, 1.0]), stiffness=K(0.0), damping=K(0.0))
    c = np.array([L * np.sin(0.6), 0, 1.0 - L * np.cos(0.6)])
    e = make([body(mass=m, center=c, inertia=(0.02, 0.03, 0.04), v0=(0, 1.2, 0))], [sph])

    def energy(eng):
        s = eng.state()
        r = quat_to_matrix(s.quat[0])
        iw = r @ np.diag([0.02, 0.03, 0.04]) @ r.T
        return 0.5 * m * s.vel[0] @ s.vel[0] + 0.5 * s.omega[0] @ iw @ s.omega[0] + m * 9.81 * s.center[0, 2]

    e0 = energy(e)
    _, es = run(e, 5.0, 1e-3, record=energy)
    assert max(abs(np.array(es) - e0)) / (m * 9.81 * L) < 1e-6
    # the body really swings in 3-D
    assert abs(e.state().center[0, 1]) > 0.05


def test_pointline_keeps_the_point_on_the_line():
    direction = np.array([1.0, 0.0, -1.0]) / np.sqrt(2)
    p0 = np.array([0.0, 0.0, 1.0])
    pl = Link("pointline", "slider", body1=0, point=p0, axis=direction, stiffness=K(0.0), damping=K(0.0))
    c0 = p0 + np.array([0.1, 0.05, -0.2])
    e = make([body(mass=1.0, center=c0, inertia=(0.01, 0.02, 0.03))], [pl])

    def dist(eng):
        s = eng.state()
        p = s.center[0] + quat_to_matrix(s.quat[0]) @ (p0 - c0)
        d = p - p0
        return np.linalg.norm(d - (d @ direction) * direction), d @ direction

    _, rec = run(e, 1.0, 1e-3, record=dist)
    rec = np.array(rec)
    assert rec[:, 0].max() < 1e-6
    assert rec[-1, 1] > 0.5  # it slid down the line


def test_pulley_ratio():
    r1, r2 = 0.3, 0.05
    wheel = body("wheel", mass=3.0, center=(1.0, 0, 0.6), inertia=(0.2, 0.3, 0.2), tdof=(1, 0, 1), rdof=(0, 1, 0))
    gear = body("gear", mass=0.5, center=(1.0, 0, 1.2), inertia=(0.01, 0.02, 0.01), tdof=(1, 0, 1), rdof=(0, 1, 0))
    hinge = Link("hinge", "wheel_hinge", body1=0, point=np.array([1.0, 0, 0.6]), axis=np.array([0.0, 1, 0]),
                 stiffness=K(0.0), damping=K(0.0))
    pulley = Link("pulley", "belt", body1=0, body2=1, point=np.array([1.0, 0, 1.2]), axis=np.array([0.0, 1, 0]),
                  radius1=r1, radius2=r2)
    e = make([wheel, gear], [hinge, pulley], is2d=True)
    t = 0.0
    for _k in range(2000):
        loads = BodyLoads(force=np.array([[0, 0, -3 * 9.81], [0, 0, -0.5 * 9.81]]),
                          torque=np.array([[0, 2.0 * np.sin(3 * t), 0], [0, -0.1, 0]]))
        e.advance(t, 1e-3, loads, commit=True)
        t += 1e-3
    s = e.state()
    assert abs(s.omega[0, 1]) > 0.1
    assert s.omega[1, 1] * r2 == pytest.approx(s.omega[0, 1] * r1, rel=1e-6)
    np.testing.assert_allclose(s.center, [[1.0, 0, 0.6], [1.0, 0, 1.2]], atol=1e-9)


def test_variable_stiffness_switch_matches_a_constant_run_from_the_same_state():
    """The seed's test: k = c = 0 until 5 s, then 100 and 500; after the switch the motion equals that of a
    constant-coefficient run started from the state at 5 s."""
    m = 10.0
    ks = ScalarSeries((0.0, 5.0, 5.0, 10.0), (0.0, 0.0, 100.0, 100.0))
    cs = ScalarSeries((0.0, 5.0, 5.0, 10.0), (0.0, 0.0, 500.0, 500.0))

    def system(kk, cc, z0, v0):
        sp = Link("linearspring", "pto", body1=1, body2=0, point=np.array([0, 0, z0]), point2=np.zeros(3),
                  stiffness=kk, damping=cc, rest_length=1.0)
        return make([anchor(), body(mass=m, center=(0, 0, z0), tdof=(0, 0, 1), rdof=(0, 0, 0), v0=(0, 0, v0))], [sp])

    dt = 1e-3
    ea = system(ks, cs, 1.0, 2.0)
    grav = BodyLoads(force=np.array([[0.0, 0.0, -m * 9.81 * 0.1]]), torque=np.zeros((1, 3)))
    t = 0.0
    for _ in range(5000):
        ea.advance(t, dt, grav, commit=True)
        t += dt
    s5 = ea.state()
    eb = system(K(100.0), K(500.0), s5.center[0, 2], s5.vel[0, 2])
    za, zb = [], []
    tb = 0.0
    for _ in range(3000):
        ea.advance(t, dt, grav, commit=True)
        eb.advance(tb, dt, grav, commit=True)
        t += dt
        tb += dt
        za.append(ea.state().center[0, 2])
        zb.append(eb.state().center[0, 2])
    np.testing.assert_allclose(za, zb, atol=1e-9)
    assert np.ptp(za) > 0.01


def test_trial_advance_does_not_commit():
    e = make([body(v0=(1, 0, 0))])
    trial = e.advance(0.0, 0.5, BodyLoads.zeros(1), commit=False)
    assert trial.center[0][0] == pytest.approx(0.5)
    assert e.state().center[0][0] == pytest.approx(0.0)


def test_imposed_velocity_followed_and_ftpause_holds():
    series = VelocitySeries(times=(0.0, 1.0), values=((0.5, float("nan"), 0.0), (1.5, float("nan"), 0.0)))
    e = make([body(linearvel=series)], ftpause=0.2)
    ts, rec = run(e, 1.0, 1e-3, record=lambda eng: (eng.state().center[0].copy(), eng.state().vel[0].copy()))
    c = np.array([r[0] for r in rec])
    v = np.array([r[1] for r in rec])
    held = ts <= 0.2 + 1e-9
    assert np.all(c[held] == 0.0) and np.all(v[held] == 0.0)
    after = ~held
    np.testing.assert_allclose(v[after, 0], 0.5 + ts[after], atol=1e-9)
    np.testing.assert_allclose(v[after, 2], 0.0, atol=1e-9)
    # x follows the integral of the imposed velocity from the end of the pause
    expected = [0.5 * (t - 0.2) + 0.5 * (t * t - 0.04) for t in ts[after]]
    np.testing.assert_allclose(c[after, 0], expected, atol=2e-3)


def test_pointline_loop_is_a_clear_error():
    a = body("a", center=(0, 0, -1))
    hinge = Link("hinge", "h", body1=0, point=np.zeros(3), axis=np.array([0, 1.0, 0]), stiffness=K(0), damping=K(0))
    pl = Link("pointline", "p", body1=0, point=np.zeros(3), axis=np.array([1.0, 0, 0]), stiffness=K(0), damping=K(0))
    with pytest.raises(MultibodyModelError, match="loop"):
        make([a], [hinge, pl])


def test_coulomb_damper_reports_fc_while_sliding():
    m, fc = 1.0, 2.0
    damper = Link("coulombdamping", "damper", body1=1, body2=0, point=np.array([0.0, 0, 0]),
                  point2=np.array([-2.0, 0, 0]), coulomb_force=fc, rest_length=2.0)
    e = make([anchor(), body(mass=m, tdof=(1, 0, 0), rdof=(0, 0, 0), v0=(1.0, 0, 0))], [damper])
    run(e, 0.1, 1e-3, gravity=np.zeros(3))
    # sliding away from the anchor (dL/dt > 0): the damper pulls back with Fc
    assert e.state().vel[0, 0] == pytest.approx(1.0 - fc / m * 0.1, rel=1e-3)
    np.testing.assert_allclose(e.report()["link_force"][0], [-fc, 0, 0], rtol=1e-3)
