"""27 boxes and a ball settling in an open box tank (no fluid): engine time and deepest overlap.

Run: ``python examples/collisions/boxes_in_tank.py [NSC|SMC] [t_end] [dt]`` (default NSC 1.0 1e-4).
The tank is a drawn ``boxfill all^top`` (five walls, thin boxes); the boxes (0.1 m, pvc) are stacked 3×3×3
with small gaps, the ball (steel, r = 0.06 m) dropped above them; dp = 0.02 m, distancedp = 0.5.

Measured here (2 cores, idle; 2026-12-15): 1 s at dt = 1e-4 takes 1.6 s of engine time with NSC and 5.7 s
with SMC (4.0 substeps per step on average: SMC substeps resolve each contact point's own frequency); deepest
overlap 0.42 mm (NSC) / 0.11 mm (SMC), limit distancedp·dp = 10 mm.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from sphlink.multibody.contacts import ContactSettings
from sphlink.multibody.geometry import BodyGeometry, CollisionShape, box_pieces
from sphlink.multibody.interface import BodyLoads
from sphlink.multibody.mujoco import MujocoEngine
from sphlink.multibody.system import Body, MultibodySystem

DP = 0.02
R = 0.5 * DP
PVC = {"Kfric": 0.15, "Restitution_Coefficient": 0.6, "Young_Modulus": 3.0e9, "PoissonRatio": 0.3}
STEEL = {"Kfric": 0.35, "Restitution_Coefficient": 0.8, "Young_Modulus": 2.1e11, "PoissonRatio": 0.35}


def _body(name: str, kind: str, center, mass: float, inertia, pieces, mat) -> Body:
    return Body(name=name, mkbound=0, mk=10, kind=kind, mass=mass, center=np.asarray(center, float),
                inertia=np.asarray(inertia, float), translation_dof=np.ones(3, bool), rotation_dof=np.ones(3, bool),
                linearvelini=np.zeros(3), angularvelini=np.zeros(3), material=mat,
                geometry=BodyGeometry(tuple(pieces), R))


def build(method: str = "NSC") -> MujocoEngine:
    """The engine with the tank, 27 boxes and the ball."""
    tank = _body("tank", "fixed", (0, 0, 0.2), 0.0, np.zeros((3, 3)),
                 box_pieces(np.array([-0.3, -0.3, 0.0]), np.array([0.3, 0.3, 0.6]), R,
                            faces=["bottom", "left", "right", "front", "back"]), STEEL)
    bodies = [tank]
    s, m = 0.1, 1.0
    inertia = m * s * s / 6.0 * np.eye(3)
    for i in range(3):
        for j in range(3):
            for k in range(3):
                c = np.array([(i - 1) * 0.14, (j - 1) * 0.14, 0.08 + k * 0.13]) + 0.003 * np.array([k, -k, 0])
                bodies.append(_body(f"box{i}{j}{k}", "floating", c, m, inertia,
                                    box_pieces(c - s / 2, c + s / 2, R), PVC))
    c = np.array([0.02, 0.01, 0.55])
    bodies.append(_body("ball", "floating", c, 2.0, 0.4 * 2.0 * 0.06 ** 2 * np.eye(3),
                        [CollisionShape("sphere", c, np.eye(3), np.array([0.06 + R]))], STEEL))
    e = MujocoEngine()
    e.configure(MultibodySystem(bodies=tuple(bodies), gravity=np.array([0, 0, -9.81]),
                                contacts=ContactSettings(method, 0.5, DP)))
    return e


def settle(e: MujocoEngine, t_end: float = 1.0, dt: float = 1e-4) -> dict[str, float]:
    """Run with gravity; engine time [s] and the deepest overlap of collision surfaces seen [m]."""
    masses = np.array([b.mass for b in e.system.floating])
    loads = BodyLoads(masses[:, None] * np.array([0, 0, -9.81]), np.zeros((len(masses), 3)))
    t, wall, deepest, substeps = 0.0, 0.0, 0.0, 0
    for k in range(int(round(t_end / dt))):
        t0 = time.perf_counter()
        e.advance(t, dt, loads, commit=True)
        wall += time.perf_counter() - t0
        substeps += e.substeps
        t += dt
        if k % 10 == 0:
            deepest = max(deepest, e.contact_depth())
    s = e.state()
    return {"engine_s": wall, "deepest_m": deepest, "max_speed": float(np.abs(s.vel).max()),
            "min_z": float(s.center[:, 2].min()), "mean_substeps": substeps / max(1, int(round(t_end / dt)))}


if __name__ == "__main__":
    method = sys.argv[1] if len(sys.argv) > 1 else "NSC"
    t_end = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
    dt = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-4
    eng = build(method)
    print(eng.summary())
    print(method, settle(eng, t_end, dt))
