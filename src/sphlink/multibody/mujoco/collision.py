"""Body–body contacts for the MuJoCo engine: geoms, contact pairs, NSC parameters and the SMC force loop.

Every collision piece of :mod:`sphlink.multibody.geometry` becomes a MuJoCo geom of its body (box, sphere,
cylinder, or a convex mesh asset), with ``contype = conaffinity = 0`` so that MuJoCo's own broad phase makes no
contact. Which pieces may touch is an explicit list of ``<contact><pair>`` (every piece of a body with every
piece of another, except between two non-floating bodies), so each pair carries its own parameters: the
Chrono combination of the two materials (:func:`sphlink.multibody.contacts.combine`), ``imposefric``
included. MuJoCo's geom-level combination (friction = max) is never used.

NSC: the pairs live in the dynamics model and MuJoCo's constraint solver handles them (elliptic friction
cones, condim 3: sliding friction, no rolling or torsional friction, as Chrono's defaults). Their ``solref`` is
rewritten before every step (:meth:`ContactModel.nsc_prepare`): natural frequency ω = π/(N·dt)
(:func:`sphlink.multibody.contacts.nsc_omega`) and the pair's damping ratio ζ(e). An impact at closing
speed v would then overlap the surfaces by v·N·dt/π (38 mm at 7 m/s and dt = 1.44e-3, more than the 25 mm
thickness of a dp = 0.05 case): a pair whose impact would overlap more than :data:`NSC_MAX_OVERLAP` of the
thickness gets a stiffer contact for that impact and the step is split into substeps that resolve it
(at most :data:`NSC_MAX_SUBSTEPS`).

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

from sphlink.multibody import contact_kernels
from sphlink.multibody.contacts import (
    CHRONO_MIN_BOUNCE_SPEED,
    NSC_STEPS_PER_CONTACT,
    ContactError,
    ContactSettings,
    Material,
    chrono_beta,
    combine,
    damping_ratio,
    effective_moduli,
    hertz_beta,
    nsc_omega,
    nsc_stiffness,
)
from sphlink.multibody.geometry import BodyGeometry, CollisionShape
from sphlink.rotations import matrix_to_quat, rotate_quats

__all__ = ["ContactModel", "ContactError", "body_motion", "SMC_OMEGA_DT", "SMC_MAX_SUBSTEPS",
           "CONTACT_IMPEDANCE", "IMPEDANCE_WIDTH", "FRICTION_IMPRATIO", "NSC_MAX_OVERLAP", "NSC_MAX_SUBSTEPS"]

#: Largest ω·Δt of an SMC contact within one substep (0.2: ~15 substeps per contact; the sphere rebound is
#: the same as with 0.1 (+3.06 % vs +3.11 % of e²h), 0.3 lets a resting box drift).
SMC_OMEGA_DT = 0.2
#: Most SMC substeps in one step.
SMC_MAX_SUBSTEPS = 2000
#: Impedance of the NSC contacts (solimp dmin, dmax): dmin at zero overlap, dmax beyond the width
#: :data:`IMPEDANCE_WIDTH` (see :mod:`sphlink.multibody.contacts`, "resting contacts").
CONTACT_IMPEDANCE = (0.5, 0.99)
#: Width of the impedance ramp in units of the one-step free-fall displacement g·dt² (rewritten every step).
IMPEDANCE_WIDTH = 20.0
#: Deepest overlap of an NSC impact, as a fraction of the thickness r = distancedp·dp: a faster impact than
#: NSC_MAX_OVERLAP·r·π/(N·dt) gets a stiffer contact and the step is split into substeps (nsc_prepare).
NSC_MAX_OVERLAP = 0.5
#: Most NSC substeps in one step.
NSC_MAX_SUBSTEPS = 64
#: MuJoCo ``impratio``: the friction rows' regularisation is the normal rows' divided by this, so that a
#: resting contact (impedance ≈ 0.9) sticks as firmly as one with d = 0.99 (creep speed ∝ (1 − d)/d / impratio).
FRICTION_IMPRATIO = 10.0


def _fmt(v) -> str:
    return " ".join(repr(float(x)) for x in np.asarray(v, float).ravel())


def body_motion(model: mujoco.MjModel, data: mujoco.MjData,
                bid: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre of mass [m], its velocity [m/s] and the angular velocity [rad/s] (world frame, (N, 3) each) of the
    MuJoCo bodies ``bid``. ``cvel`` = (ω, v) of the point ``subtree_com[root]`` moving with the body, moved to
    the centre of mass (what ``mj_objectVelocity`` does, for all bodies at once); needs ``mj_comVel``."""
    return contact_kernels.body_motion(data.xipos, data.cvel, data.subtree_com, model.body_rootid,
                                       np.asarray(bid, np.int64))


class ContactModel:
    """The contact part of a MuJoCo model (see the module docstring).

    Args:
        bodies: the system's bodies; a body collides when its ``geometry`` is a
            :class:`~sphlink.multibody.geometry.BodyGeometry` with pieces.
        settings: the case's contact settings.
    """

    def __init__(self, bodies, settings: ContactSettings, gravity: float = 9.81) -> None:
        self.settings = settings
        self.gravity = float(gravity) if gravity > 0 else 9.81  #: |g| [m/s²], the scale of the impedance width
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
        self.chrono_rules = settings.restitution == "chrono"  # Chrono's restitution rules (compatibility)
        # NSC contact events (nsc_prepare): per pair, whether one is on, its ζ and its held stiffness ω (0: ω_base)
        self._in_event = np.zeros(len(self.pairs), bool)
        self._zeta_now = self.zeta.copy()
        self._omega_event = np.zeros(len(self.pairs))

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
            quat = _fmt(matrix_to_quat(pc.rot))
            common = f'name="b{i}_g{k}" pos="{pos}" quat="{quat}" contype="0" conaffinity="0" group="3"'
            if pc.kind == "mesh":
                out.append(f'<geom {common} type="mesh" mesh="b{i}_m{k}"/>')
            else:
                out.append(f'<geom {common} type="{pc.kind}" size="{_fmt(pc.size)}"/>')
        return "".join(out)

    def pairs_xml(self) -> str:
        imp = f"{CONTACT_IMPEDANCE[0]} {CONTACT_IMPEDANCE[1]} 0.001 0.5 2"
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
        self._ids = np.asarray(body_ids, int)  # MuJoCo body id of each system body
        self.geom_body = np.full(model.ngeom, -1, int)  # system body index of each geom of the dynamics model
        if not self.smc:
            for i, names in self.geom_names.items():
                for nm in names:
                    self.geom_body[mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, nm)] = i
            self._dyn_pair_index = np.full((model.ngeom, model.ngeom), -1, int)
            for k, (gi, gj, _, _) in enumerate(self.pairs):
                a = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, gi)
                b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, gj)
                self._dyn_pair_index[a, b] = self._dyn_pair_index[b, a] = k
        self.mass = np.array([b.mass if b.kind == "floating" else math.inf for b in self.bodies])
        # reach of each body's collision geoms from its centre of mass [m] (the NSC look-ahead margin)
        self._base_dt = -1.0  # dt of the pairs' parameters when they were last set to ω_base (nsc_prepare)
        self._rbound = np.zeros(len(self.bodies))
        if not self.smc:
            for g in range(model.ngeom):
                i = self.geom_body[g]
                if i >= 0:
                    arm = np.linalg.norm(model.geom_pos[g] - model.body_ipos[model.geom_bodyid[g]])
                    self._rbound[i] = max(self._rbound[i], arm + float(model.geom_rbound[g]))
        body_pairs = sorted({(i, j) for _, _, i, j in self.pairs})  # the body pairs that may touch
        self._bpair_i = np.array([i for i, _ in body_pairs], np.int64)
        self._bpair_j = np.array([j for _, j in body_pairs], np.int64)
        floating = np.isfinite(self.mass)
        self._inv_mass = np.where(floating, 1.0 / self.mass, 0.0)
        inertia = np.asarray(model.body_inertia, float)[self._ids]
        self._inv_inertia = np.where(floating[:, None] & (inertia > 0), 1.0 / np.where(inertia > 0, inertia, 1.0),
                                     0.0)  # principal moments of the MuJoCo bodies; fixed bodies: 0
        if self.smc:
            self._build_detection()

    def nsc_prepare(self, model: mujoco.MjModel, data: mujoco.MjData, dt: float, commit: bool,
                    vel: np.ndarray, omega: np.ndarray) -> int:
        """Before an NSC step of ``dt`` from the current state (``vel``, ``omega``: (F, 3) velocities of the
        floating bodies there [m/s, rad/s]): sets every pair's stiffness, damping and impedance width and
        returns the number of substeps the step needs (module docstring, NSC). ``commit``: keep the contact
        events' state (a predictor step leaves it as it was).

        Contacts are looked for up to the distance the bodies can close within the step (the pairs' ``gap``:
        MuJoCo reports those contacts but leaves them out of the solver). A pair's contact *event* begins at the step in
        which one of its points will close the remaining gap g at its closing speed v (g < v·dt) or already
        overlaps, and ends when none does. At its beginning it gets, and keeps to its end, the stiffness
        ω = max(ω_base, v/(NSC_MAX_OVERLAP·r)) (overlap v/ω ≤ NSC_MAX_OVERLAP of the thickness r) and its
        restitution: e, or under Chrono's rules (:data:`sphlink.multibody.contacts.RESTITUTION_RULES`) e if
        g < e·v·dt, else e·g/(v·dt), none under the minimum bounce speed. ω returns to ω_base = π/(N·dt) once
        the pair is nearly at rest (closing speed and overlap a tenth of an impact's). Substeps: enough that
        every pair's ω·Δt ≤ π/N.
        """
        npair = len(self.pairs)
        if not npair:
            return 1
        omega_base = nsc_omega(dt)
        r = self.settings.thickness
        closing = contact_kernels.max_closing_speed(self._bpair_i, self._bpair_j, vel, omega, self._slot,
                                                    self._rbound)  # no two bodies approach faster [m/s]
        if (not self.chrono_rules and not self._omega_event.any()
                and closing < NSC_MAX_OVERLAP * r * omega_base):
            # no two bodies can close fast enough to need a stiffer contact: no look-ahead needed
            if self._base_dt != dt:  # (the pairs keep their parameters from the last such step)
                if self._base_dt < 0.0:  # coming from a step with look-ahead
                    model.pair_gap[:] = 0.0
                k, b = nsc_stiffness(omega_base, self.zeta)
                model.pair_solref[:, 0] = -k
                model.pair_solref[:, 1] = -b
                model.pair_solimp[:, 2] = IMPEDANCE_WIDTH * self.gravity * dt * dt
                self._base_dt = dt
            if commit:
                self._in_event[:] = False
            return 1
        self._base_dt = -1.0
        # MuJoCo detects a pair's contacts up to margin + gap and solves those within margin (0)
        model.pair_gap[:] = 1.5 * closing * dt  # what can close within the step, and half a step to spare
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_comVel(model, data)
        mujoco.mj_collision(model, data)
        centre, vel, omega = body_motion(model, data, self._ids)
        n = data.ncon
        con = data.contact
        pair, _, _, vn, _, _ = contact_kernels.contact_kinematics(
            con.geom[:n], con.frame[:n, :3], con.pos[:n], self.geom_body, self._dyn_pair_index, vel, omega, centre,
            self.mass)
        in_event, v_close, depth, gap = contact_kernels.contact_events(pair, vn, con.dist[:n], dt, npair)
        omega_event = np.where(in_event, self._omega_event, 0.0)
        zeta = np.where(in_event, self._zeta_now, self.zeta)
        need = v_close / (NSC_MAX_OVERLAP * r) if r > 0 else np.zeros(npair)
        need = np.where(need > omega_base, need, 0.0)
        for k in np.nonzero(in_event & ~self._in_event)[0]:  # events that begin in this step
            if self.chrono_rules:
                e, v, g = float(self.rest[k]), float(v_close[k]), float(gap[k])
                e_now = e if g <= 0.0 or g < e * v * dt else e * g / (v * dt)
                zeta[k] = damping_ratio(e_now if e_now * v > CHRONO_MIN_BOUNCE_SPEED else 0.0)
        omega_event = np.maximum(omega_event, need)
        resting = (v_close < 0.1 * NSC_MAX_OVERLAP * r * omega_base) & (depth < 0.1 * NSC_MAX_OVERLAP * r)
        omega_event[resting] = 0.0
        w = np.maximum(omega_base, omega_event)
        k, b = nsc_stiffness(w, zeta)
        model.pair_solref[:, 0] = -k
        model.pair_solref[:, 1] = -b
        model.pair_solimp[:, 2] = IMPEDANCE_WIDTH * self.gravity * (math.pi / (NSC_STEPS_PER_CONTACT * w)) ** 2
        if commit:
            self._in_event, self._zeta_now, self._omega_event = in_event, zeta, omega_event
        nsub = math.ceil(float(w.max()) / omega_base - 1e-9)
        return int(min(NSC_MAX_SUBSTEPS, max(1, nsub)))

    def state_dict(self) -> dict[str, np.ndarray]:
        """The contact events' bookkeeping (a checkpoint)."""
        return {"in_event": self._in_event.copy(), "zeta_now": self._zeta_now.copy(),
                "omega_event": self._omega_event.copy(), "base_dt": np.asarray(self._base_dt)}

    def load_state_dict(self, d: dict[str, np.ndarray]) -> None:
        if d["in_event"].shape != self._in_event.shape:
            raise ValueError("the checkpoint has another number of contact pairs")
        self._in_event = np.array(d["in_event"], bool)
        self._zeta_now = np.array(d["zeta_now"], float)
        self._omega_event = np.array(d["omega_event"], float)
        self._base_dt = float(d["base_dt"])

    def nsc_loads(self, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """Contact force and torque (about the centre) on each floating body from MuJoCo's last solve."""
        nf = len(self.float_bodies)
        n = data.ncon
        if not n:
            return np.zeros((nf, 3)), np.zeros((nf, 3))
        con = data.contact
        return contact_kernels.nsc_loads(con.efc_address[:n], con.frame[:n], data.efc_force, con.pos[:n],
                                         con.geom[:n], self.geom_body, self._slot, data.xipos[self._ids], nf)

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
        self._mocap_sys = np.asarray(self._mocap_of, int)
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
        beta = chrono_beta if self.chrono_rules else hertz_beta
        self.beta = np.array([beta(float(e)) for e in self.rest])  # Hertz damping coefficient per pair

    def smc_contacts(self, model: mujoco.MjModel, data: mujoco.MjData,
                     lookahead: float = 0.0) -> dict[str, np.ndarray] | None:
        """Contacts of the dynamics pose moved ahead by ``lookahead`` seconds at constant velocities (the
        midpoint of a substep: forces evaluated there make the explicit substep conserve energy of an elastic
        contact; at the start of the substep it would gain ω·Δt/2 of it per step). ``data`` must have current
        ``mj_kinematics``, ``mj_comPos`` and ``mj_comVel``."""
        dm, dd = self.det_model, self.det_data
        ids = self._ids
        centre, vel, omega = body_motion(model, data, ids)
        centre += lookahead * vel
        if len(self._mocap_id):
            k = self._mocap_sys
            dd.mocap_pos[self._mocap_id] = centre[k]
            dd.mocap_quat[self._mocap_id] = rotate_quats(data.xquat[ids[k]], omega[k] * lookahead)
        mujoco.mj_kinematics(dm, dd)
        mujoco.mj_collision(dm, dd)
        n = dd.ncon
        if not n:
            return None
        con = dd.contact
        normal = con.frame[:n, :3]
        pos = con.pos[:n]
        pair, b1, b2, vn, vt, m_eff = contact_kernels.contact_kinematics(
            con.geom[:n], normal, pos, self.det_geom_body, self._pair_index, vel, omega, centre, self.mass)
        share, m_point = contact_kernels.contact_masses(b1, b2, normal, pos, centre, self._inv_mass,
                                                        data.ximat[ids], self._inv_inertia)
        if not self.chrono_rules:  # Chrono: the body-pair mass at every point (contacts.py, SMC)
            m_eff = share
        return {"pair": pair, "b1": b1, "b2": b2, "normal": normal, "pos": pos, "delta": -con.dist[:n], "vn": vn,
                "vt": vt, "m_eff": m_eff, "m_point": m_point, "centre": centre}

    def smc_substeps(self, c: dict[str, np.ndarray] | None, dt: float) -> int:
        """Number of substeps that resolve the stiffest current contact (module docstring)."""
        if c is None:
            return 1
        p = c["pair"]
        r = self.settings.effective_radius
        vn = np.minimum(c["vn"], 0.0)
        m = c["m_point"]  # the mass each contact moves alone: its natural frequency
        d_peak = (15.0 * m * vn * vn / (16.0 * self.e_eff[p] * math.sqrt(r))) ** 0.4
        d = np.maximum(np.maximum(c["delta"], d_peak), 0.0)
        sn = 2.0 * self.e_eff[p] * np.sqrt(r * d)
        omega = float(np.max(np.sqrt(sn / m)))
        return int(min(SMC_MAX_SUBSTEPS, max(1, math.ceil(omega * dt / SMC_OMEGA_DT))))

    def smc_loads(self, c: dict[str, np.ndarray] | None, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """Hertz forces and torques (about the centres) on the floating bodies for contacts ``c``."""
        nf = len(self.float_bodies)
        if c is None:
            return np.zeros((nf, 3)), np.zeros((nf, 3))
        return contact_kernels.smc_loads(c["pair"], c["b1"], c["b2"], c["normal"], c["pos"], c["delta"], c["vn"],
                                         c["vt"], c["m_eff"], c["centre"], self._slot, self.e_eff, self.g_eff,
                                         self.beta, self.mu, self.settings.effective_radius, dt, nf)
