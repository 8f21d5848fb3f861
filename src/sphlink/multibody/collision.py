"""Body–body contacts for the MuJoCo engine: geoms, contact pairs, NSC parameters and the SMC force loop.

Every collision piece of :mod:`sphlink.multibody.geometry` becomes a MuJoCo geom of its body (box, sphere,
cylinder, or a convex mesh asset), with ``contype = conaffinity = 0`` so that MuJoCo's own broad phase makes no
contact. Which pieces may touch is an explicit list of ``<contact><pair>`` (every piece of a body with every
piece of another, except between two non-floating bodies), so each pair carries its own parameters: the
Chrono combination of the two materials (:func:`sphlink.multibody.contacts.combine`), ``imposefric``
included. MuJoCo's geom-level combination (friction = max) is never used.

NSC: the pairs live in the dynamics model and MuJoCo's constraint solver handles them (elliptic friction
cones, condim 3: sliding friction, no rolling or torsional friction, as Chrono's defaults). Their ``solref`` is
rewritten before every step from dt (:func:`sphlink.multibody.contacts.nsc_stiffness`) and the pair's damping
ratio ζ(e).

SMC: contacts are off in the dynamics model (``<flag contact="disable"/>``). A second, detection-only model
holds the same geoms on mocap bodies and the same pairs: before every (sub)step the poses of the dynamics model
are copied in, ``mj_kinematics`` + ``mj_collision`` give the contact points (depth, normal, position), the Hertz
law gives the forces and they are applied through ``xfrc_applied`` for that (sub)step. The step is split into
substeps when a contact is stiff for dt: the substep keeps ω·Δt ≤ :data:`SMC_OMEGA_DT` with ω = √(Sn/m_eff) at
the larger of the current overlap and Hertz's peak overlap for the current closing speed (at most
:data:`SMC_MAX_SUBSTEPS`).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from sphlink.multibody.contacts import (
    ContactError,
    ContactSettings,
    Material,
    combine,
    damping_ratio,
    effective_moduli,
    hertz_forces,
    nsc_stiffness,
)
from sphlink.multibody.geometry import BodyGeometry, CollisionShape

__all__ = ["ContactModel", "ContactError", "SMC_OMEGA_DT", "SMC_MAX_SUBSTEPS", "CONTACT_IMPEDANCE"]

#: Largest ω·Δt of an SMC contact within one substep.
SMC_OMEGA_DT = 0.1
#: Most SMC substeps in one step.
SMC_MAX_SUBSTEPS = 2000
#: Constant impedance of the NSC contacts (solimp d0 = dwidth).
CONTACT_IMPEDANCE = 0.99


def _fmt(v) -> str:
    return " ".join(repr(float(x)) for x in np.asarray(v, float).ravel())


def _rotate_quats(q: np.ndarray, rotvec: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) turned further by world rotation vectors (N, 3) [rad]: q' = exp(rotvec) ⊗ q."""
    ang = np.linalg.norm(rotvec, axis=1)
    s = np.where(ang > 1e-300, np.sin(0.5 * ang) / np.where(ang > 1e-300, ang, 1.0), 0.5)
    w1 = np.cos(0.5 * ang)
    x1, y1, z1 = (rotvec * s[:, None]).T
    w2, x2, y2, z2 = np.asarray(q, float).T
    out = np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                    w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def _quat(rot: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rot, float).ravel())
    return q


class ContactModel:
    """The contact part of a MuJoCo model (see the module docstring).

    Args:
        bodies: the system's bodies; a body collides when its ``geometry`` is a
            :class:`~sphlink.multibody.geometry.BodyGeometry` with pieces.
        settings: the case's contact settings.
    """

    def __init__(self, bodies, settings: ContactSettings) -> None:
        self.settings = settings
        self.smc = settings.method == "SMC"
        self.bodies = bodies
        self.materials: dict[int, Material] = {}
        self.pieces: dict[int, tuple[CollisionShape, ...]] = {}
        for i, b in enumerate(bodies):
            g = b.geometry
            if not isinstance(g, BodyGeometry) or not g.pieces:
                continue
            mat = b.material
            if not isinstance(mat, Material):
                mat = Material.from_properties(mat, g.imposefric, b.name, self.smc)
            elif self.smc and not (mat.young and mat.poisson is not None):
                raise ContactError(f"body {b.name!r}: SMC contacts need Young_Modulus and PoissonRatio")
            self.materials[i] = mat
            self.pieces[i] = g.pieces
        self.geom_names: dict[int, list[str]] = {i: [f"b{i}_g{k}" for k in range(len(p))]
                                                 for i, p in self.pieces.items()}
        # body pairs that may touch, and their parameters
        self.pairs: list[tuple[str, str, int, int]] = []
        idx = sorted(self.pieces)
        for a_pos, i in enumerate(idx):
            for j in idx[a_pos + 1:]:
                if bodies[i].kind != "floating" and bodies[j].kind != "floating":
                    continue
                for gi in self.geom_names[i]:
                    for gj in self.geom_names[j]:
                        self.pairs.append((gi, gj, i, j))
        npair = len(self.pairs)
        self.mu = np.zeros(npair)
        self.rest = np.zeros(npair)
        for k, (_, _, i, j) in enumerate(self.pairs):
            self.mu[k], self.rest[k] = combine(self.materials[i], self.materials[j])
        self.zeta = np.array([damping_ratio(e) for e in self.rest])

    @property
    def active(self) -> bool:
        return bool(self.pairs)

    def summary(self) -> str:
        """One line: method, bodies, pieces, pairs."""
        npc = sum(len(p) for p in self.pieces.values())
        how = ("MuJoCo contact pairs, elliptic cones" if not self.smc else
               "Hertz law by sphlink on a detection-only model, forces through xfrc_applied")
        return (f"contacts: {self.settings.method} ({how}); {len(self.pieces)} colliding bodies, {npc} pieces, "
                f"{len(self.pairs)} piece pairs, thickness {self.settings.thickness:g} m")

    # ------------------------------------------------------------------ XML
    def assets_xml(self) -> str:
        out = []
        for i, pcs in self.pieces.items():
            for k, pc in enumerate(pcs):
                if pc.kind == "mesh":
                    out.append(f'<mesh name="b{i}_m{k}" vertex="{_fmt(pc.verts)}"/>')
        return "".join(out)

    def geoms_xml(self, i: int, frame_origin: np.ndarray) -> str:
        """Geoms of body ``i`` in a body frame at ``frame_origin`` with world axes (t = 0)."""
        out = []
        for k, pc in enumerate(self.pieces.get(i, ())):
            pos = _fmt(np.asarray(pc.pos) - frame_origin)
            quat = _fmt(_quat(pc.rot))
            common = f'name="b{i}_g{k}" pos="{pos}" quat="{quat}" contype="0" conaffinity="0" group="3"'
            if pc.kind == "mesh":
                out.append(f'<geom {common} type="mesh" mesh="b{i}_m{k}"/>')
            else:
                out.append(f'<geom {common} type="{pc.kind}" size="{_fmt(pc.size)}"/>')
        return "".join(out)

    def pairs_xml(self) -> str:
        imp = f"{CONTACT_IMPEDANCE} {CONTACT_IMPEDANCE} 0.001 0.5 2"
        out = []
        for k, (gi, gj, _, _) in enumerate(self.pairs):
            mu = float(self.mu[k])
            out.append(f'<pair geom1="{gi}" geom2="{gj}" condim="3" friction="{mu!r} {mu!r} 0 0 0" '
                       f'solref="-1e6 -1e3" solimp="{imp}" margin="0" gap="0"/>')
        return "<contact>" + "".join(out) + "</contact>" if out else ""

    # ------------------------------------------------------------------ binding
    def bind(self, model: mujoco.MjModel, body_ids: list[int], float_bodies: list[int]) -> None:
        """Ids in the dynamics model; builds the detection model for SMC."""
        self.model = model
        self.body_ids = body_ids
        self.float_bodies = float_bodies
        self._slot = np.full(len(self.bodies), -1, int)
        self._slot[np.asarray(float_bodies, int)] = np.arange(len(float_bodies))
        self.geom_body = np.full(model.ngeom, -1, int)  # system body index of each geom of the dynamics model
        if not self.smc:
            for i, names in self.geom_names.items():
                for nm in names:
                    self.geom_body[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, nm)] = i
        self.mass = np.array([b.mass if b.kind == "floating" else math.inf for b in self.bodies])
        if self.smc:
            self._build_detection()

    def update_nsc(self, dt: float) -> None:
        """Pair stiffness and damping for step ``dt`` (NSC)."""
        if self.smc or not self.pairs:
            return
        k, b = nsc_stiffness(dt, self.zeta)
        self.model.pair_solref[:, 0] = -k
        self.model.pair_solref[:, 1] = -b

    def nsc_loads(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Contact force and torque (about the centre) on each floating body from MuJoCo's last solve."""
        nf = len(self.float_bodies)
        force = np.zeros((nf, 3))
        torque = np.zeros((nf, 3))
        n = data.ncon
        if not n:
            return force, torque
        con = data.contact
        adr = np.asarray(con.efc_address[:n], int)
        ok = adr >= 0
        if not ok.any():
            return force, torque
        frame = np.asarray(con.frame[:n], float).reshape(n, 3, 3)[ok]
        fc = data.efc_force[adr[ok][:, None] + np.arange(3)[None, :]]
        fw = np.einsum("cij,ci->cj", frame, fc)  # world force of geom1 on geom2
        pos = np.asarray(con.pos[:n], float)[ok]
        geoms = np.asarray(con.geom[:n], int)[ok]
        for side, sgn in ((1, 1.0), (0, -1.0)):
            self._accumulate(force, torque, self.geom_body[geoms[:, side]], sgn * fw, pos, data.xipos)
        return force, torque

    def _accumulate(self, force: np.ndarray, torque: np.ndarray, body: np.ndarray, f: np.ndarray, pos: np.ndarray,
                    centres: np.ndarray, by_body: bool = False) -> None:
        """Add forces ``f`` at points ``pos`` to the floating bodies ``body`` (system indices); ``centres``: the
        bodies' centres, indexed by MuJoCo body id (``by_body`` False) or by system index."""
        slot = self._slot[body]
        sel = slot >= 0
        if not sel.any():
            return
        idx = body[sel] if by_body else np.asarray(self.body_ids, int)[body[sel]]
        arm = pos[sel] - centres[idx]
        np.add.at(force, slot[sel], f[sel])
        np.add.at(torque, slot[sel], np.cross(arm, f[sel]))

    # ------------------------------------------------------------------ SMC
    def _build_detection(self) -> None:
        parts = []
        self._mocap_of: list[int] = []
        for i in sorted(self.pieces):
            b = self.bodies[i]
            c = np.asarray(b.center, float)
            if b.kind == "floating":
                parts.append(f'<body name="b{i}" pos="{_fmt(c)}" mocap="true">{self.geoms_xml(i, c)}</body>')
                self._mocap_of.append(i)
            else:
                parts.append(f'<body name="b{i}" pos="{_fmt(c)}">{self.geoms_xml(i, c)}</body>')
        assets = self.assets_xml()
        pairs = "".join(f'<pair geom1="{gi}" geom2="{gj}" condim="3" margin="0" gap="0"/>'
                        for gi, gj, _, _ in self.pairs)
        xml = ('<mujoco model="sphlink_detection"><compiler angle="radian"/>'
               + (f"<asset>{assets}</asset>" if assets else "")
               + f'<worldbody>{"".join(parts)}</worldbody><contact>{pairs}</contact></mujoco>')
        self.det_model = mujoco.MjModel.from_xml_string(xml)
        self.det_data = mujoco.MjData(self.det_model)
        dm = self.det_model
        self._mocap_id = np.array([dm.body_mocapid[mujoco.mj_name2id(dm, mujoco.mjtObj.mjOBJ_BODY, f"b{i}")]
                                   for i in self._mocap_of], int)
        self._mocap_dyn = np.array([self.body_ids[i] for i in self._mocap_of], int)
        self.det_geom_body = np.full(dm.ngeom, -1, int)
        for i, names in self.geom_names.items():
            for nm in names:
                self.det_geom_body[mujoco.mj_name2id(dm, mujoco.mjtObj.mjOBJ_GEOM, nm)] = i
        ng = dm.ngeom
        mats = self.materials
        self._pair_index = np.full((ng, ng), -1, int)
        for k, (gi, gj, _, _) in enumerate(self.pairs):
            a = mujoco.mj_name2id(dm, mujoco.mjtObj.mjOBJ_GEOM, gi)
            b = mujoco.mj_name2id(dm, mujoco.mjtObj.mjOBJ_GEOM, gj)
            self._pair_index[a, b] = self._pair_index[b, a] = k
        self.e_eff = np.zeros(len(self.pairs))
        self.g_eff = np.zeros(len(self.pairs))
        for k, (_, _, i, j) in enumerate(self.pairs):
            self.e_eff[k], self.g_eff[k] = effective_moduli(mats[i], mats[j])

    def smc_contacts(self, model: mujoco.MjModel, data: mujoco.MjData,
                     lookahead: float = 0.0) -> dict[str, np.ndarray] | None:
        """Contacts of the dynamics pose moved ahead by ``lookahead`` seconds at constant velocities (the
        midpoint of a substep: forces evaluated there make the explicit substep conserve energy of an elastic
        contact; at the start of the substep it would gain ω·Δt/2 of it per step). ``data`` must have current
        ``mj_kinematics``, ``mj_comPos`` and ``mj_comVel``."""
        dm, dd = self.det_model, self.det_data
        nb = len(self.bodies)
        ids = np.asarray(self.body_ids, int)
        omega = data.cvel[ids, :3]
        vel = self._point_velocity(model, data, ids, data.xipos[ids])
        centre = data.xipos[ids] + lookahead * vel
        if len(self._mocap_id):
            k = np.asarray(self._mocap_of, int)
            dd.mocap_pos[self._mocap_id] = centre[k]
            dd.mocap_quat[self._mocap_id] = _rotate_quats(data.xquat[ids[k]], omega[k] * lookahead)
        mujoco.mj_kinematics(dm, dd)
        mujoco.mj_collision(dm, dd)
        n = dd.ncon
        if not n:
            return None
        con = dd.contact
        geoms = np.asarray(con.geom[:n], int)
        pair = self._pair_index[geoms[:, 0], geoms[:, 1]]
        b1 = self.det_geom_body[geoms[:, 0]]
        b2 = self.det_geom_body[geoms[:, 1]]
        normal = np.asarray(con.frame[:n], float)[:, :3]
        pos = np.asarray(con.pos[:n], float)
        delta = -np.asarray(con.dist[:n], float)
        v1 = vel[b1] + np.cross(omega[b1], pos - centre[b1])
        v2 = vel[b2] + np.cross(omega[b2], pos - centre[b2])
        vrel = v2 - v1
        vn = np.einsum("ij,ij->i", vrel, normal)
        vt = vrel - vn[:, None] * normal
        m1, m2 = self.mass[b1], self.mass[b2]
        m_eff = 1.0 / (1.0 / m1 + 1.0 / m2)  # a fixed body has infinite mass
        assert nb == len(centre)
        return {"pair": pair, "b1": b1, "b2": b2, "normal": normal, "pos": pos, "delta": delta, "vn": vn,
                "vt": vt, "m_eff": m_eff, "centre": centre}

    @staticmethod
    def _point_velocity(model: mujoco.MjModel, data: mujoco.MjData, bid: np.ndarray, pos: np.ndarray) -> np.ndarray:
        cvel = data.cvel[bid]
        root = model.body_rootid[bid]
        return cvel[:, 3:] + np.cross(cvel[:, :3], pos - data.subtree_com[root])

    def smc_substeps(self, c: dict[str, np.ndarray] | None, dt: float) -> int:
        """Number of substeps that resolve the stiffest current contact (module docstring)."""
        if c is None:
            return 1
        p = c["pair"]
        r = self.settings.effective_radius
        vn = np.minimum(c["vn"], 0.0)
        d_peak = (15.0 * c["m_eff"] * vn * vn / (16.0 * self.e_eff[p] * math.sqrt(r))) ** 0.4
        d = np.maximum(np.maximum(c["delta"], d_peak), 0.0)
        sn = 2.0 * self.e_eff[p] * np.sqrt(r * d)
        omega = float(np.max(np.sqrt(sn / c["m_eff"])))
        return int(min(SMC_MAX_SUBSTEPS, max(1, math.ceil(omega * dt / SMC_OMEGA_DT))))

    def smc_loads(self, c: dict[str, np.ndarray] | None, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Hertz forces and torques (about the centres) on the floating bodies for contacts ``c``."""
        nf = len(self.float_bodies)
        force = np.zeros((nf, 3))
        torque = np.zeros((nf, 3))
        if c is None:
            return force, torque
        p = c["pair"]
        fn, ft = hertz_forces(c["delta"], c["vn"], c["vt"], self.e_eff[p], self.g_eff[p], self.rest[p], self.mu[p],
                              c["m_eff"], self.settings.effective_radius, dt)
        f2 = fn[:, None] * c["normal"] + ft
        self._accumulate(force, torque, c["b2"], f2, c["pos"], c["centre"], by_body=True)
        self._accumulate(force, torque, c["b1"], -f2, c["pos"], c["centre"], by_body=True)
        return force, torque

