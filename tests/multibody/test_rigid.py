"""The built-in rigid engine without fluid, against exact solutions and conservation laws."""

from __future__ import annotations

import numpy as np
import pytest

from sphlink.case.model import VelocitySeries
from sphlink.multibody.interface import BodyLoads, Engine, quat_to_matrix
from sphlink.multibody.rigid import RigidEngine
from sphlink.multibody.system import Body, MultibodySystem

G = np.array([0.0, 0.0, -9.81])


def body(mass=2.0, inertia=((1.0, 0, 0), (0, 2.0, 0), (0, 0, 3.0)), tdof=(1, 1, 1), rdof=(1, 1, 1),
         v0=(0, 0, 0), w0=(0, 0, 0), **kw) -> Body:
    return Body(name="b", mkbound=0, mk=10, kind="floating", mass=mass, center=np.array([0.1, 0.2, 0.3]),
                inertia=np.asarray(inertia, float), translation_dof=np.array(tdof, bool),
                rotation_dof=np.array(rdof, bool), linearvelini=np.array(v0, float) * np.array(tdof),
                angularvelini=np.array(w0, float), **kw)


def engine(*bodies, ftpause=0.0, is2d=False) -> RigidEngine:
    e = RigidEngine()
    e.configure(MultibodySystem(bodies=tuple(bodies), gravity=G, is2d=is2d, ftpause=ftpause))
    return e


def gravity_loads(e: RigidEngine) -> BodyLoads:
    return BodyLoads(force=e.mass[:, None] * G[None, :], torque=np.zeros((len(e.mass), 3)))


def test_is_an_engine():
    assert isinstance(RigidEngine(), Engine)


def test_ballistic_fall_exact():
    e = engine(body(v0=(1.0, 0.5, 2.0)))
    t, dt = 0.0, 1e-3
    for _ in range(1000):
        e.advance(t, dt, gravity_loads(e), commit=True)
        t += dt
    s = e.state()
    x0, v0 = np.array([0.1, 0.2, 0.3]), np.array([1.0, 0.5, 2.0])
    np.testing.assert_allclose(s.center[0], x0 + v0 * t + 0.5 * G * t * t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.vel[0], v0 + G * t, rtol=0, atol=1e-12)


def test_trial_advance_does_not_commit():
    e = engine(body(v0=(1, 0, 0)))
    trial = e.advance(0.0, 0.5, gravity_loads(e), commit=False)
    assert trial.center[0][0] == pytest.approx(0.6)
    assert e.state().center[0][0] == pytest.approx(0.1)


def test_torque_free_asymmetric_body_conserves_momentum_and_energy():
    inertia = np.array([[2.0, 0.3, -0.1], [0.3, 3.0, 0.2], [-0.1, 0.2, 5.0]])
    e = engine(body(inertia=inertia, w0=(0.4, 2.0, 0.3)))
    zero = BodyLoads.zeros(1)

    def invariants():
        s = e.state()
        r = quat_to_matrix(s.quat[0])
        iw = r @ inertia @ r.T
        return iw @ s.omega[0], 0.5 * s.omega[0] @ iw @ s.omega[0]

    l0, k0 = invariants()
    t, dt = 0.0, 1e-3
    for _ in range(10_000):
        e.advance(t, dt, zero, commit=True)
        t += dt
    l1, k1 = invariants()
    assert np.linalg.norm(l1 - l0) / np.linalg.norm(l0) < 1e-6
    assert abs(k1 - k0) / k0 < 1e-6
    # and it really tumbled (the intermediate axis is unstable): the orientation changed a lot
    assert abs(e.state().quat[0][0]) < 0.99


def test_dof_masks_keep_locked_coordinates():
    e = engine(body(tdof=(0, 0, 1), rdof=(0, 1, 0), v0=(3, 3, 1), w0=(1, 1, 1)))
    rng = np.random.default_rng(0)
    t, dt = 0.0, 1e-3
    for _ in range(500):
        loads = BodyLoads(force=rng.normal(size=(1, 3)) * 10, torque=rng.normal(size=(1, 3)))
        e.advance(t, dt, loads, commit=True)
        t += dt
    s = e.state()
    assert s.center[0][0] == 0.1 and s.center[0][1] == 0.2  # exactly
    assert s.vel[0][0] == 0.0 and s.vel[0][1] == 0.0
    r = quat_to_matrix(s.quat[0])
    np.testing.assert_allclose(r[:, 1], [0, 1, 0], atol=1e-12)  # only rotation about y
    assert s.omega[0][0] == 0.0 and s.omega[0][2] == 0.0


def test_imposed_velocity_series():
    lin = VelocitySeries(times=(0.0, 1.0), values=((0.0, float("nan"), 0.0), (2.0, float("nan"), 0.0)))
    e = engine(body(linearvel=lin))
    t, dt = 0.0, 1e-3
    for _ in range(1000):
        e.advance(t, dt, gravity_loads(e), commit=True)
        t += dt
    s = e.state()
    assert s.vel[0][0] == pytest.approx(2.0)
    assert s.center[0][0] == pytest.approx(0.1 + 1.0, abs=1e-9)  # integral of 2t over [0, 1]
    assert s.vel[0][2] == pytest.approx(0.0)  # z imposed to 0: gravity does not act
    assert s.center[0][2] == pytest.approx(0.3)


def test_ftpause_holds_bodies_still():
    e = engine(body(v0=(1, 0, 0)), ftpause=0.5)
    t, dt = 0.0, 0.01
    while t < 0.5 - 1e-12:
        s = e.advance(t, dt, gravity_loads(e), commit=True)
        t += dt
        assert (s.vel == 0).all()
    np.testing.assert_allclose(e.state().center[0], [0.1, 0.2, 0.3])
    e.advance(t, dt, gravity_loads(e), commit=True)
    assert e.state().vel[0][0] == pytest.approx(1.0)
