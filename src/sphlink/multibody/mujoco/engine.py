"""The MuJoCo engine: floating and fixed bodies with links, behind the engine protocol.

Nothing outside this package (:mod:`sphlink.multibody.mujoco`) imports ``mujoco``; the fluid side talks to this
class only through :class:`~sphlink.multibody.interface.Engine`.

Model. Every body frame sits at the body's centre of mass with world axes at t = 0 (the inertia tensor of the
case is given in that frame), so the body quaternion is the rotation since t = 0, as the protocol wants.
MuJoCo works in generalised coordinates on a kinematic tree, which keeps joints exact. The tree is a spanning
forest of the link graph, grown breadth-first from the ground (the world and the ``bodyfixed`` bodies):

- a body reached through a ``hinge`` becomes a child of the other body with a hinge joint at ``rotpoint``
  about ``rotvector``; ``spheric`` gives a ball joint; ``pointline`` a slide joint along ``slidingvector``
  followed by a ball joint at ``rotpoint`` (a hinge about ``rotvector`` when given; nothing when
  ``rotvector2`` is given too). In 2-D, ball joints become hinges about y.
- a link between two bodies already in the tree closes a loop: an equality constraint (``connect`` at the
  point, twice along the axis for a hinge). ``pointline`` cannot close a loop (error).
- a body that no joint link reaches is free: slide joints along the free world axes of ``translationDOF``
  then a ball joint (all rotations free) or hinges about the free axes of ``rotationDOF``, so locked
  coordinates stay exactly constant (2-D: x, z and rotation about y).
- ``pulley``: body2 gets a hinge to the ground at ``rotpoint`` about ``rotvector`` (if the tree does not give
  it one) and a joint equality ``q2 = (r1/r2)·q1`` couples it to body1's hinge: ``r1·ω1 = r2·ω2``, the same
  sense of rotation (open belt).

Forces. Torsional stiffness and damping of hinge/spheric/pointline are MuJoCo joint springs and dampers on the
rotational joint(s) (spring at the t = 0 pose). ``link_linearspring`` is a spatial tendon between two sites
with ``stiffness``, ``damping`` and ``springlength`` = ``rest_length``: ``F = −k(L − L0) − c·L̇``.
``link_coulombdamping`` is a spatial tendon with ``frictionloss`` = Fc: MuJoCo's dry-friction constraint,
which holds the tendon still while the other loads stay below Fc and opposes the motion with Fc when it
slides. DualSPHysics applies ``−Fc·sign(L̇)``, which is never zero and makes the body chatter around rest
(spec coupling.md §7.10); the constraint gives the physical stick–slip instead. Variable coefficients are
written into the model before every step.

Equality constraints (loops, pulleys) are MuJoCo's soft constraints made stiff: time constant 2·dt (MuJoCo's
safe minimum) and impedance 0.9999; measured violation of a pulley ratio < 1e-9 at dt = 1e-3.

Time. ``advance(t, dt, loads, commit)`` restores the committed state, writes the loads into
``xfrc_applied`` (world frame, at the centre of mass), sets the time step to dt and takes one ``mj_step``.
Gravity is off in MuJoCo: the loads already contain ``m·g``.

Integrator. RK4 (4th order, so energy and periods of springs and pendulums are right at the coupling's small
dt), except with NSC contacts: MuJoCo's ``Euler`` (semi-implicit: velocities first, then positions with the new
velocities; joint damping implicit), because a contact switching on or off inside a step makes the motion only
first-order accurate whatever the integrator, and RK4 runs the constraint solver four times per step: 27 boxes
and a ball settling in a tank cost 0.90 ms per step with RK4 and 0.30 ms with Euler in MuJoCo (measured here,
2026-12; the constraint solve is 80 % of it, collision detection 7 %). ``implicitfast`` costs the same but
let a resting stack of three boxes slide sideways (3 cm in 2 s at dt = 1e-3), Euler does not. SMC keeps RK4:
its dynamics model has no constraint contacts (an RK4 substep costs ~40 µs for 28 bodies) and the Hertz force,
evaluated at the substep's midpoint, is then integrated exactly as a constant force, which keeps the rebound
energy right (with the semi-implicit integrators an SMC sphere rebounded 11 % low).
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field

import mujoco
import numpy as np

from sphlink.multibody.interface import BodyLoads, BodyStates
from sphlink.multibody.mujoco.collision import FRICTION_IMPRATIO, ContactModel, body_motion
from sphlink.multibody.system import Link, MultibodySystem, series_value
from sphlink.rotations import quat_to_matrix

__all__ = ["MujocoEngine", "MultibodyModelError"]

#: Impedance of the equality constraints (MuJoCo solimp d0 = dwidth): close to 1 = nearly hard.
EQUALITY_IMPEDANCE = 0.9999


class MultibodyModelError(ValueError):
    """The links of a system cannot be built (e.g. a point-line joint closing a kinematic loop)."""


@dataclass
class _Node:
    body: int  # index into system.bodies
    parent: int | None  # index into system.bodies, None = world
    joints: list[str] = field(default_factory=list)  # XML of the joints
    via: Link | None = None


def _fmt(v) -> str:
    return " ".join(repr(float(x)) for x in np.asarray(v, float).ravel())


def _unit(v: np.ndarray, what: str) -> np.ndarray:
    v = np.asarray(v, float)
    n = float(np.linalg.norm(v))
    if not n > 0:
        raise MultibodyModelError(f"{what} must be a non-zero vector")
    return v / n


def _rotation_vector(q: np.ndarray) -> np.ndarray:
    """Rotation vector (axis·angle, rad) of a unit quaternion (w, x, y, z)."""
    w = float(np.clip(q[0], -1.0, 1.0))
    if w < 0:
        q = -q
        w = -w
    s = float(np.linalg.norm(q[1:]))
    if s < 1e-15:
        return 2.0 * np.asarray(q[1:], float)
    return 2.0 * math.atan2(s, w) * np.asarray(q[1:], float) / s


class MujocoEngine:
    """Multibody engine on MuJoCo (see the module docstring).

    Args:
        integrator: MuJoCo integrator name (``"RK4"``, ``"Euler"``, ``"implicit"``, ``"implicitfast"``), or
            None (default): ``Euler`` with NSC body–body contacts, RK4 otherwise (see the module docstring,
            "Integrator").
    """

    name = "MuJoCo"
    version = mujoco.__version__

    def __init__(self, integrator: str | None = None) -> None:
        self.requested_integrator = integrator
        self.integrator = integrator or "RK4"
        self.system: MultibodySystem | None = None
        self.model: mujoco.MjModel | None = None
        self.data: mujoco.MjData | None = None
        self.xml = ""
        self.warnings: list[str] = []
        self._report: dict[str, np.ndarray] = {}

    # ------------------------------------------------------------------ model building
    def configure(self, system: MultibodySystem) -> None:
        self.system = system
        self.contacts: ContactModel | None = None
        if system.contacts is not None:
            cm = ContactModel(system.bodies, system.contacts, float(np.linalg.norm(system.gravity)))
            self.contacts = cm if cm.active else None
        nsc = self.contacts is not None and not self.contacts.smc
        self.integrator = self.requested_integrator or ("Euler" if nsc else "RK4")
        self.xml = self._build_xml(system)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        m = self.model
        self._bid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f"b{i}") for i in range(len(system.bodies))]
        self._float_bodies = [i for i, b in enumerate(system.bodies) if b.kind == "floating"]
        self._float_bid = np.array([self._bid[i] for i in self._float_bodies], dtype=int)
        if self.contacts is not None:
            self.contacts.bind(m, self._bid, self._float_bodies)
        self._contact_load = (np.zeros((len(self._float_bodies), 3)), np.zeros((len(self._float_bodies), 3)))
        self.substeps = 1  #: substeps of the last advance (NSC impacts, SMC stiff contacts)
        self._mass = np.array([system.bodies[i].mass for i in self._float_bodies])
        self._link_joints = {name: [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, j) for j in js]
                             for name, js in self._link_joint_names.items()}
        self._tendon = {name: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, name) for name in self._tendon_names}
        self._has_friction_tendons = bool(m.ntendon) and bool(np.any(m.tendon_frictionloss > 0))
        # free bodies' joints as (joint id, world axis or -1 for a ball), for imposed velocities
        self._free_joints = {i: [(mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, jn),
                                  -1 if jn.endswith("_r") else int(jn[-1])) for jn in names]
                             for i, names in self._free_joint_names.items()}
        self._imposed = [k for k, i in enumerate(self._float_bodies)
                         if system.bodies[i].linearvel is not None or system.bodies[i].angularvel is not None]
        for k in list(self._imposed):
            if self._float_bodies[k] not in self._free_joints:
                self.warnings.append(f"body {system.bodies[self._float_bodies[k]].name!r}: imposed velocities "
                                     "need a body without links; ignored")
                self._imposed.remove(k)
        mujoco.mj_forward(m, self.data)
        self._set_initial_velocities(system)
        self._commit_save()
        self._paused = system.ftpause > 0
        if self._paused:
            self.data.qvel[:] = 0.0
            self._commit_save()
        self._report = self._make_report(BodyLoads.zeros(len(self._float_bodies)))

    def _build_xml(self, system: MultibodySystem) -> str:
        bodies = system.bodies
        n = len(bodies)
        ground = {i for i, b in enumerate(bodies) if b.kind != "floating"}
        for b in bodies:
            if b.kind == "moving":
                self.warnings.append(f"body {b.name!r}: moving bodies are held fixed by the MuJoCo engine")
        joint_links = [lk for lk in system.links if lk.kind in ("hinge", "spheric", "pointline")]
        pulleys = [lk for lk in system.links if lk.kind == "pulley"]
        self._link_joint_names: dict[str, list[str]] = {}
        self._free_joint_names: dict[int, list[str]] = {}
        self._tendon_names: list[str] = []
        nodes: dict[int, _Node] = {}
        equalities: list[str] = []
        placed = set(ground)
        # edges: (link, body_a, body_b); pulleys add a hinge of body2 to the ground
        edges: list[tuple[Link, int | None, int]] = []
        for lk in joint_links:
            edges.append((lk, lk.body2, lk.body1))
        pulley_hinges: dict[str, Link] = {}
        for lk in pulleys:
            if lk.body2 is None:
                raise MultibodyModelError(f"link {lk.name!r}: a pulley needs two bodies")
            hinge = Link("hinge", f"{lk.name}_hinge2", body1=lk.body2, body2=None, point=lk.point, axis=lk.axis)
            pulley_hinges[lk.name] = hinge
            edges.append((hinge, None, lk.body2))

        def is_ground(k: int | None) -> bool:
            return k is None or k in ground

        # breadth-first growth from the ground
        pending = deque(edges)
        progress = True
        while pending and progress:
            progress = False
            for _ in range(len(pending)):
                lk, a, b = pending.popleft()
                a_in = is_ground(a) or a in placed
                b_in = is_ground(b) or b in placed
                if a_in and not b_in:
                    nodes[b] = self._joint_node(system, lk, child=b, parent=a)
                    placed.add(b)
                    progress = True
                elif b_in and not a_in:
                    nodes[a] = self._joint_node(system, lk, child=a, parent=b)
                    placed.add(a)
                    progress = True
                elif a_in and b_in:
                    equalities.extend(self._loop_equality(system, lk))
                    progress = True
                else:
                    pending.append((lk, a, b))
        for lk, a, b in pending:  # links between floating bodies that never reach the ground: root one end
            if a is not None and a not in placed:
                nodes[a] = self._free_node(system, a)
                placed.add(a)
            if b not in placed:
                nodes[b] = self._joint_node(system, lk, child=b, parent=a)
                placed.add(b)
            elif a is not None:
                equalities.extend(self._loop_equality(system, lk))
        for i, b in enumerate(bodies):
            if b.kind == "floating" and i not in placed:
                nodes[i] = self._free_node(system, i)
                placed.add(i)
        # pulley couplings: q2 = ratio * q1
        for lk in pulleys:
            j1 = self._hinge_joint_of(lk.body1, nodes, lk)
            j2 = self._link_joint_names[pulley_hinges[lk.name].name][0]
            n1 = nodes[lk.body1].via
            a1 = _unit(n1.axis, f"link {n1.name!r} rotvector")  # type: ignore[union-attr]
            v = _unit(lk.axis, f"link {lk.name!r} rotvector")
            if abs(abs(float(a1 @ v)) - 1.0) > 1e-6:
                raise MultibodyModelError(f"link {lk.name!r}: the hinge of body1 ({n1.name!r}) must be parallel "  # type: ignore[union-attr]
                                          "to the pulley's rotvector")
            if not (lk.radius1 > 0 and lk.radius2 > 0):
                raise MultibodyModelError(f"link {lk.name!r}: radius and radius2 must be positive")
            ratio = lk.radius1 / lk.radius2 * float(np.sign(a1 @ v))
            equalities.append(f'<joint name="{lk.name}" joint1="{j2}" joint2="{j1}" polycoef="0 {ratio!r} 0 0 0" '
                              f'solimp="{EQUALITY_IMPEDANCE} {EQUALITY_IMPEDANCE} 0.001 0.5 2"/>')
        # springs and dampers: spatial tendons between sites
        sites: dict[int | None, list[str]] = {}
        tendons: list[str] = []
        for lk in system.links:
            if lk.kind not in ("linearspring", "coulombdamping"):
                continue
            for k, (body, p) in enumerate(((lk.body1, lk.point), (lk.body2, lk.point2))):
                c = np.zeros(3) if body is None else np.asarray(bodies[body].center, float)
                sites.setdefault(body, []).append(f'<site name="{lk.name}_p{k + 1}" pos="{_fmt(np.asarray(p) - c)}"/>')
            if lk.kind == "linearspring":
                k0 = lk.stiffness.at(0.0) if lk.stiffness else 0.0
                c0 = lk.damping.at(0.0) if lk.damping else 0.0
                attrs = (f'stiffness="{k0!r}" damping="{c0!r}" springlength="{float(lk.rest_length)!r}"')
            else:
                attrs = (f'frictionloss="{float(lk.coulomb_force)!r}" '
                         f'solimpfriction="{EQUALITY_IMPEDANCE} {EQUALITY_IMPEDANCE} 0.001 0.5 2"')
            tendons.append(f'<spatial name="{lk.name}" {attrs}><site site="{lk.name}_p1"/>'
                           f'<site site="{lk.name}_p2"/></spatial>')
            self._tendon_names.append(lk.name)
        # assemble the tree
        children: dict[int | None, list[int]] = {}
        for i, nd in nodes.items():
            children.setdefault(nd.parent if nd.parent is not None and nd.parent not in ground else None,
                                []).append(i)

        def body_xml(i: int, parent_center: np.ndarray) -> str:
            b = bodies[i]
            c = np.asarray(b.center, float)
            inner = [f'<inertial pos="0 0 0" mass="{float(b.mass)!r}" fullinertia="{self._fullinertia(b.inertia)}"/>']
            if i in nodes:
                inner.extend(nodes[i].joints)
            inner.extend(sites.get(i, []))
            if nsc:
                inner.append(cm.geoms_xml(i, c))  # type: ignore[union-attr]
            inner.extend(body_xml(k, c) for k in children.get(i, []))
            return f'<body name="b{i}" pos="{_fmt(c - parent_center)}">' + "".join(inner) + "</body>"

        cm = self.contacts
        nsc = cm is not None and not cm.smc
        world = [body_xml(i, np.zeros(3)) for i in children.get(None, [])]
        for i in sorted(ground):  # fixed bodies: static, welded to the world
            c = np.asarray(bodies[i].center, float)
            geoms = cm.geoms_xml(i, c) if nsc else ""  # type: ignore[union-attr]
            world.append(f'<body name="b{i}" pos="{_fmt(c)}">' + "".join(sites.get(i, [])) + geoms + "</body>")
        world.extend(sites.get(None, []))
        for i in range(n):
            if i not in nodes and i not in ground:
                raise AssertionError(f"body {i} was not placed")
        assets = cm.assets_xml() if nsc else ""  # type: ignore[union-attr]
        option = (f'<option gravity="0 0 0" integrator="{{}}" timestep="1e-4" cone="elliptic" '
                  f'impratio="{FRICTION_IMPRATIO!r}"/>' if nsc else
                  '<option gravity="0 0 0" integrator="{}" timestep="1e-4"><flag contact="disable"/></option>')
        xml = ('<mujoco model="sphlink"><compiler angle="radian" autolimits="true" balanceinertia="true"/>'
               + option.format(self.integrator)
               + (f"<asset>{assets}</asset>" if assets else "")
               + f'<worldbody>{"".join(world)}</worldbody>'
               + (cm.pairs_xml() if nsc else "")  # type: ignore[union-attr]
               + (f'<tendon>{"".join(tendons)}</tendon>' if tendons else "")
               + (f'<equality>{"".join(equalities)}</equality>' if equalities else "")
               + "</mujoco>")
        return xml

    @staticmethod
    def _fullinertia(inertia: np.ndarray) -> str:
        i = np.asarray(inertia, float)
        return _fmt([i[0, 0], i[1, 1], i[2, 2], i[0, 1], i[0, 2], i[1, 2]])

    def _coeffs(self, lk: Link) -> str:
        k = lk.stiffness.at(0.0) if lk.stiffness is not None else 0.0
        c = lk.damping.at(0.0) if lk.damping is not None else 0.0
        return f'stiffness="{k!r}" damping="{c!r}"'

    def _joint_node(self, system: MultibodySystem, lk: Link, child: int, parent: int | None) -> _Node:
        """The joints that make ``child`` follow ``lk`` relative to ``parent``."""
        c = np.asarray(system.bodies[child].center, float)
        p = np.asarray(lk.point, float) - c
        names: list[str] = []
        joints: list[str] = []

        def add(kind: str, axis: np.ndarray | None, spring: bool) -> None:
            jn = f"{lk.name}_j{len(names)}"
            names.append(jn)
            ax = f' axis="{_fmt(axis)}"' if axis is not None else ""
            coeffs = self._coeffs(lk) if spring else ""
            joints.append(f'<joint name="{jn}" type="{kind}" pos="{_fmt(p)}"{ax} {coeffs}/>')

        y = np.array([0.0, 1.0, 0.0])
        if lk.kind == "hinge":
            add("hinge", _unit(lk.axis, f"link {lk.name!r} rotvector"), True)
        elif lk.kind == "spheric":
            add("hinge", y, True) if system.is2d else add("ball", None, True)
        elif lk.kind == "pointline":
            add("slide", _unit(lk.axis, f"link {lk.name!r} slidingvector"), False)
            has2 = lk.axis2 is not None and np.linalg.norm(lk.axis2) > 0
            has3 = has2 and lk.axis3 is not None and np.linalg.norm(lk.axis3) > 0
            if has3:
                pass  # no rotation
            elif has2:
                add("hinge", _unit(lk.axis2, f"link {lk.name!r} rotvector"), True)
            elif system.is2d:
                add("hinge", y, True)
            else:
                add("ball", None, True)
        else:
            raise AssertionError(lk.kind)
        body = system.bodies[child]
        default_t = np.array([True, not system.is2d, True])
        default_r = np.array([system.is2d is False, True, system.is2d is False])
        if not (np.array_equal(body.translation_dof, default_t) and np.array_equal(body.rotation_dof, default_r)):
            self.warnings.append(f"body {body.name!r}: translationDOF/rotationDOF are ignored for a "
                                 f"body attached by link {lk.name!r} (the link defines its motion)")
        self._link_joint_names[lk.name] = names
        return _Node(child, parent, joints, lk)

    def _free_node(self, system: MultibodySystem, i: int) -> _Node:
        b = system.bodies[i]
        joints = []
        names = []
        for a, free in enumerate(b.translation_dof):
            if free:
                axis = np.eye(3)[a]
                joints.append(f'<joint name="b{i}_t{a}" type="slide" axis="{_fmt(axis)}"/>')
                names.append(f"b{i}_t{a}")
        rdof = np.asarray(b.rotation_dof, bool)
        if rdof.all():
            joints.append(f'<joint name="b{i}_r" type="ball"/>')
            names.append(f"b{i}_r")
        else:
            for a, free in enumerate(rdof):
                if free:
                    joints.append(f'<joint name="b{i}_r{a}" type="hinge" axis="{_fmt(np.eye(3)[a])}"/>')
                    names.append(f"b{i}_r{a}")
        if not joints:  # fully locked: MuJoCo needs no joint; the body stays put
            pass
        self._free_joint_names[i] = names
        return _Node(i, None, joints, None)

    def _hinge_joint_of(self, body: int, nodes: dict[int, _Node], lk: Link) -> str:
        nd = nodes.get(body)
        if nd is None or nd.via is None or nd.via.kind != "hinge":
            raise MultibodyModelError(f"link {lk.name!r}: body1 of a pulley must be attached by a link_hinge "
                                      "(DualSPHysics warns: 'The body also should belong to a link_hinge')")
        return self._link_joint_names[nd.via.name][0]

    def _loop_equality(self, system: MultibodySystem, lk: Link) -> list[str]:
        if lk.kind == "pointline":
            raise MultibodyModelError(f"link {lk.name!r}: a link_pointline between two bodies already joined to "
                                      "the ground by other links (a kinematic loop) is not supported")
        if lk.stiffness is not None and (lk.stiffness.at(0.0) != 0 or lk.stiffness.variable) or (
                lk.damping is not None and (lk.damping.at(0.0) != 0 or lk.damping.variable)):
            self.warnings.append(f"link {lk.name!r} closes a kinematic loop: its stiffness and damping are ignored")
        imp = f'solimp="{EQUALITY_IMPEDANCE} {EQUALITY_IMPEDANCE} 0.001 0.5 2"'
        b1 = f"b{lk.body1}" if lk.body1 is not None else "world"
        b2 = f"b{lk.body2}" if lk.body2 is not None else "world"
        pts = [np.asarray(lk.point, float)]
        if lk.kind == "hinge":
            ax = _unit(lk.axis, f"link {lk.name!r} rotvector")
            scale = max(1e-3, float(np.linalg.norm(np.asarray(system.bodies[lk.body1].center) - pts[0])))
            pts.append(pts[0] + scale * ax)
        out = []
        for k, pt in enumerate(pts):
            c1 = np.asarray(system.bodies[lk.body1].center, float) if lk.body1 is not None else np.zeros(3)
            # connect: anchor in body1's frame; MuJoCo places body2's point at the same world point at t = 0
            out.append(f'<connect name="{lk.name}_c{k}" body1="{b1}" body2="{b2}" anchor="{_fmt(pt - c1)}" {imp}/>')
        return out

    # ------------------------------------------------------------------ state handling
    def _set_initial_velocities(self, system: MultibodySystem) -> None:
        """Generalised velocities that best give each floating body its initial (v, ω) (least squares)."""
        m, d = self.model, self.data
        rows, rhs = [], []
        jacp = np.zeros((3, m.nv))
        jacr = np.zeros((3, m.nv))
        for k, i in enumerate(self._float_bodies):
            b = system.bodies[i]
            v = np.asarray(b.linearvelini, float)
            w = np.asarray(b.angularvelini, float)
            if not (np.any(v) or np.any(w)):
                continue
            mujoco.mj_jac(m, d, jacp, jacr, d.xipos[self._float_bid[k]], self._float_bid[k])
            rows.extend([jacp.copy(), jacr.copy()])
            rhs.extend([v, w])
        if rows and m.nv:
            a = np.vstack(rows)
            sol, *_ = np.linalg.lstsq(a, np.concatenate(rhs), rcond=None)
            d.qvel[:] = sol
            mujoco.mj_forward(m, d)

    def _commit_save(self, state: BodyStates | None = None) -> None:
        d = self.data
        self._c_qpos = d.qpos.copy()
        self._c_qvel = d.qvel.copy()
        self._c_warm = d.qacc_warmstart.copy()
        self._c_time = float(d.time)
        self._c_state = self._read_states() if state is None else state.copy()

    def _restore(self) -> None:
        d = self.data
        d.qpos[:] = self._c_qpos
        d.qvel[:] = self._c_qvel
        d.qacc_warmstart[:] = self._c_warm
        d.time = self._c_time

    def _read_states(self) -> BodyStates:
        n = len(self._float_bid)
        center, vel, omega = body_motion(self.model, self.data, self._float_bid)
        quat = self.data.xquat[self._float_bid].copy().reshape(n, 4)
        if self.system is not None and self.system.is2d:
            vel[:, 1] = 0.0
            omega[:, 0] = 0.0
            omega[:, 2] = 0.0
        return BodyStates(center, quat, vel, omega)

    def _update_coefficients(self, t: float) -> None:
        m = self.model
        for lk in self.system.links:  # type: ignore[union-attr]
            if lk.kind in ("hinge", "spheric", "pointline") and lk.name in self._link_joints:
                k = lk.stiffness.at(t) if lk.stiffness is not None else 0.0
                c = lk.damping.at(t) if lk.damping is not None else 0.0
                for jid in self._link_joints[lk.name]:
                    if m.jnt_type[jid] == mujoco.mjtJoint.mjJNT_SLIDE:
                        continue
                    m.jnt_stiffness[jid] = k
                    adr = m.jnt_dofadr[jid]
                    ndof = 3 if m.jnt_type[jid] == mujoco.mjtJoint.mjJNT_BALL else 1
                    m.dof_damping[adr:adr + ndof] = c
            elif lk.kind == "linearspring":
                tid = self._tendon[lk.name]
                if lk.stiffness is not None:
                    m.tendon_stiffness[tid] = lk.stiffness.at(t)
                if lk.damping is not None:
                    m.tendon_damping[tid] = lk.damping.at(t)

    def _impose_velocities(self, t: float) -> bool:
        """Overwrite the imposed velocity components (world frame) of free bodies; True if any."""
        m, d = self.model, self.data
        for k in self._imposed:
            i = self._float_bodies[k]
            b = self.system.bodies[i]  # type: ignore[union-attr]
            lv = series_value(b.linearvel, t)
            av = series_value(b.angularvel, t)
            for jid, a in self._free_joints[i]:
                adr = m.jnt_dofadr[jid]
                jt = m.jnt_type[jid]
                if jt == mujoco.mjtJoint.mjJNT_SLIDE and lv is not None:
                    if not math.isnan(lv[a]):
                        d.qvel[adr] = lv[a]
                elif jt == mujoco.mjtJoint.mjJNT_HINGE and av is not None:
                    if not math.isnan(av[a]):
                        d.qvel[adr] = av[a]
                elif jt == mujoco.mjtJoint.mjJNT_BALL and av is not None:
                    rot = quat_to_matrix(d.xquat[self._float_bid[k]])
                    w_world = rot @ d.qvel[adr:adr + 3]
                    w_world = np.where(np.isnan(av), w_world, av)
                    d.qvel[adr:adr + 3] = rot.T @ w_world
        return bool(self._imposed)

    # ------------------------------------------------------------------ protocol
    def state(self) -> BodyStates:
        return self._c_state.copy()

    def advance(self, t: float, dt: float, loads: BodyLoads, commit: bool) -> BodyStates:
        assert self.model is not None and self.system is not None, "configure() first"
        d = self.data
        pause = self.system.ftpause
        tol = 1e-9 * max(dt, 1e-300)
        self._restore()
        if t + dt <= pause + tol:  # FtPause: bodies held still
            d.qvel[:] = 0.0
            new = self._read_states()
            new.vel[:] = 0.0
            new.omega[:] = 0.0
            if commit:
                self._paused = True
                self._commit_save()
                self._report = self._make_report(loads)
            return new
        fresh = self._paused  # velocities that differ from the committed state's
        if self._paused:
            self._set_initial_velocities(self.system)
        self._update_coefficients(t)
        d.xfrc_applied[:] = 0.0
        f = np.asarray(loads.force, float).reshape(-1, 3)
        tq = np.asarray(loads.torque, float).reshape(-1, 3)
        d.xfrc_applied[self._float_bid, :3] = f
        d.xfrc_applied[self._float_bid, 3:] = tq
        imposed = self._impose_velocities(t)
        cm = self.contacts
        if cm is not None and cm.smc:
            self._set_step(dt)
            contact_load = self._smc_steps(t, dt, f, tq)
        else:
            contact_load = self._nsc_steps(t, dt, commit, fresh or imposed)
        self._friction = self._tendon_friction()  # before the efc arrays are rebuilt below
        if imposed:
            self._impose_velocities(t + dt)
        self._derived()
        new = self._read_states()
        if commit:
            self._paused = False
            nf = len(self._float_bodies)
            self._contact_load = contact_load if contact_load is not None else (np.zeros((nf, 3)),
                                                                                np.zeros((nf, 3)))
            self._report = self._make_report(loads)
            self._commit_save(new)
        return new

    def _derived(self) -> None:
        """Positions, tendon lengths and velocities at the current qpos/qvel (mj_step leaves them at the old state);
        the full mj_fwdPosition would also redo collision detection and the constraints (0.05 ms of 0.25 ms)."""
        m, d = self.model, self.data
        if m.ntendon:
            mujoco.mj_fwdPosition(m, d)
            mujoco.mj_fwdVelocity(m, d)
        else:
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_comVel(m, d)

    def _set_step(self, h: float) -> None:
        """Integrator step h, and the joints' and dry frictions' constraint time constant 2h."""
        m = self.model
        m.opt.timestep = h
        if m.neq:
            m.eq_solref[:, 0] = 2.0 * h
            m.eq_solref[:, 1] = 1.0
        if m.ntendon:
            m.tendon_solref_fri[:, 0] = 2.0 * h
            m.tendon_solref_fri[:, 1] = 1.0

    def _nsc_steps(self, t: float, dt: float, commit: bool,
                   fresh: bool) -> tuple[np.ndarray, np.ndarray] | None:
        """NSC (or no contacts): MuJoCo steps, the step split into substeps when an impact needs a stiffer
        contact (:meth:`sphlink.multibody.mujoco.collision.ContactModel.nsc_prepare`). ``fresh``: the velocities were
        set after the restore (imposed, or the end of FtPause), so the committed state's are not the current
        ones. Returns the mean contact force and torque per floating body (None without contacts)."""
        m, d, cm = self.model, self.data, self.contacts
        if cm is None or not cm.active:
            self._set_step(dt)
            mujoco.mj_step(m, d)
            self.substeps = 1
            return cm.nsc_loads(d) if cm is not None else None
        if fresh:
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_comVel(m, d)
            _, vel, omega = body_motion(m, d, self._float_bid)
        else:  # the step starts from the committed state (advance restored it)
            vel, omega = self._c_state.vel, self._c_state.omega
        nsub = cm.nsc_prepare(m, d, dt, commit, vel, omega)
        self.substeps = nsub
        if nsub == 1:
            self._set_step(dt)
            mujoco.mj_step(m, d)
            return cm.nsc_loads(d)
        h = dt / nsub
        self._set_step(h)
        acc_f = acc_t = None
        for k in range(nsub):
            if k:
                self._impose_velocities(t + k * h)
            mujoco.mj_step(m, d)
            cf, ct = cm.nsc_loads(d)
            acc_f, acc_t = (cf, ct) if acc_f is None else (acc_f + cf, acc_t + ct)
        self._set_step(dt)
        return acc_f / nsub, acc_t / nsub

    def _smc_steps(self, t: float, dt: float, force: np.ndarray, torque: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """SMC: Hertz forces from the detection model, applied through ``xfrc_applied``; the step split into
        substeps when a contact is stiff for dt.  Returns the mean contact force and torque per floating body."""
        m, d, cm = self.model, self.data, self.contacts
        assert cm is not None

        def detect(lookahead: float) -> dict[str, np.ndarray] | None:
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_comVel(m, d)
            return cm.smc_contacts(m, d, lookahead)

        c0 = detect(0.5 * dt)
        nsub = cm.smc_substeps(c0, dt)
        h = dt / nsub
        m.opt.timestep = h
        acc_f = np.zeros_like(force)
        acc_t = np.zeros_like(torque)
        for k in range(nsub):
            if k:
                self._impose_velocities(t + k * h)
            c = c0 if nsub == 1 else detect(0.5 * h)
            cf, ct = cm.smc_loads(c, h)
            d.xfrc_applied[self._float_bid, :3] = force + cf
            d.xfrc_applied[self._float_bid, 3:] = torque + ct
            mujoco.mj_step(m, d)
            acc_f += cf
            acc_t += ct
        self.substeps = nsub
        m.opt.timestep = dt
        return acc_f / nsub, acc_t / nsub

    def _tendon_friction(self) -> dict[int, float]:
        """Dry-friction force of each tendon with frictionloss in the last step (constraint force, N)."""
        d = self.data
        out: dict[int, float] = {}
        if not self._has_friction_tendons:
            return out
        sel = np.nonzero(d.efc_type == mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON)[0]
        for r in sel:
            out[int(d.efc_id[r])] = out.get(int(d.efc_id[r]), 0.0) + float(d.efc_force[r])
        return out

    def _make_report(self, loads: BodyLoads) -> dict[str, np.ndarray]:
        """Applied loads and the force/torque of each link (world frame; the spring/damper part only, 0 for pure
        constraints, as DualSPHysics' ChronoLink_forces)."""
        m, d = self.model, self.data
        links = self.system.links  # type: ignore[union-attr]
        lf = np.zeros((len(links), 3))
        lt = np.zeros((len(links), 3))
        t = float(d.time)
        for k, lk in enumerate(links):
            if lk.kind in ("linearspring", "coulombdamping"):
                p1, p2 = self.link_points(lk)
                u = p1 - p2
                ln = float(np.linalg.norm(u))
                u = u / ln if ln > 0 else np.zeros(3)
                tid = self._tendon[lk.name]
                if lk.kind == "linearspring":
                    kk = lk.stiffness.at(t) if lk.stiffness else 0.0
                    cc = lk.damping.at(t) if lk.damping else 0.0
                    fs = -kk * (d.ten_length[tid] - lk.rest_length) - cc * d.ten_velocity[tid]
                else:
                    # the constraint force acts on the tendon length: F along u (sign as the spring's)
                    fs = getattr(self, "_friction", {}).get(tid, 0.0)
                lf[k] = fs * u
            elif lk.name in self._link_joints:
                kk = lk.stiffness.at(t) if lk.stiffness else 0.0
                cc = lk.damping.at(t) if lk.damping else 0.0
                for jid in self._link_joints[lk.name]:
                    jt = m.jnt_type[jid]
                    qa, va = m.jnt_qposadr[jid], m.jnt_dofadr[jid]
                    bid = m.jnt_bodyid[jid]
                    rot = d.xmat[bid].reshape(3, 3)
                    if jt == mujoco.mjtJoint.mjJNT_HINGE:
                        axis = rot @ m.jnt_axis[jid]
                        lt[k] += (-kk * (d.qpos[qa] - m.qpos_spring[qa]) - cc * d.qvel[va]) * axis
                    elif jt == mujoco.mjtJoint.mjJNT_BALL:
                        rv = _rotation_vector(d.qpos[qa:qa + 4])
                        lt[k] += rot @ (-kk * rv - cc * d.qvel[va:va + 3])
        cf, ct = getattr(self, "_contact_load", (np.zeros_like(loads.force), np.zeros_like(loads.torque)))
        return {"applied_force": np.asarray(loads.force, float).copy(),
                "applied_torque": np.asarray(loads.torque, float).copy(),
                "link_force": lf, "link_torque": lt,
                "contact_force": np.asarray(cf, float).copy(), "contact_torque": np.asarray(ct, float).copy()}

    def link_points(self, lk: Link) -> tuple[np.ndarray, np.ndarray]:
        """Current world positions of the two attachment points of a spring or damper link."""
        m, d = self.model, self.data
        s1 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{lk.name}_p1")
        s2 = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{lk.name}_p2")
        return d.site_xpos[s1].copy(), d.site_xpos[s2].copy()

    def body_pose(self, body: int) -> tuple[np.ndarray, np.ndarray]:
        """Centre and quaternion of ``system.bodies[body]`` (fixed bodies included)."""
        bid = self._bid[body]
        return self.data.xipos[bid].copy(), self.data.xquat[bid].copy()

    def contact_depth(self) -> float:
        """Deepest overlap of two collision surfaces at the current state [m] (0 without contact)."""
        cm = self.contacts
        if cm is None:
            return 0.0
        m, d = self.model, self.data
        if not cm.smc:
            mujoco.mj_kinematics(m, d)
            mujoco.mj_collision(m, d)
            n = d.ncon
            return float(max(0.0, -np.min(d.contact.dist[:n]))) if n else 0.0
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        c = cm.smc_contacts(m, d, 0.0)
        return float(max(0.0, c["delta"].max())) if c is not None else 0.0

    def report(self) -> dict[str, np.ndarray]:
        return {k: v.copy() for k, v in self._report.items()}

    # ------------------------------------------------------------------ checkpoints
    #: Model parameters the engine changes while it runs (time-varying coefficients, step-dependent constraint
    #: time constants, contact stiffness and look-ahead): a checkpoint keeps them.
    _MUTABLE_MODEL = ("jnt_stiffness", "dof_damping", "tendon_stiffness", "tendon_damping", "eq_solref",
                      "tendon_solref_fri", "pair_solref", "pair_solimp", "pair_gap")

    def state_dict(self) -> dict[str, np.ndarray]:
        """The engine's full state between steps (a checkpoint): MuJoCo's integration state (time, qpos, qvel,
        act, warm start, applied forces: ``mj_getState``), the committed state the next advance restarts from,
        the model parameters the engine changes, the contact-event bookkeeping and the last report."""
        m, d = self.model, self.data
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        full = np.zeros(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, d, full, spec)
        c = self._c_state
        out = {"mj_state": full, "timestep": np.asarray(m.opt.timestep), "c_qpos": self._c_qpos,
               "c_qvel": self._c_qvel, "c_warm": self._c_warm, "c_time": np.asarray(self._c_time),
               "c_center": c.center, "c_quat": c.quat, "c_vel": c.vel, "c_omega": c.omega,
               "paused": np.asarray(self._paused), "substeps": np.asarray(self.substeps),
               "contact_force": self._contact_load[0], "contact_torque": self._contact_load[1]}
        for name in self._MUTABLE_MODEL:
            out[f"model/{name}"] = np.array(getattr(m, name))
        for k, v in self._report.items():
            out[f"report/{k}"] = np.array(v)
        fr = getattr(self, "_friction", {})
        out["friction_id"] = np.array(sorted(fr), np.int64)
        out["friction"] = np.array([fr[k] for k in sorted(fr)], np.float64)
        if self.contacts is not None:
            out.update({f"contacts/{k}": v for k, v in self.contacts.state_dict().items()})
        return {k: np.array(v) for k, v in out.items()}

    def load_state_dict(self, st: dict[str, np.ndarray]) -> None:
        """Continue from a :meth:`state_dict` of an engine configured with the same system (ValueError when
        the sizes differ)."""
        m, d = self.model, self.data
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        if st["mj_state"].shape != (mujoco.mj_stateSize(m, spec),) or st["c_qpos"].shape != d.qpos.shape:
            raise ValueError("the checkpoint's MuJoCo model has other sizes than this case's")
        for name in self._MUTABLE_MODEL:
            getattr(m, name)[...] = st[f"model/{name}"]
        m.opt.timestep = float(st["timestep"])
        mujoco.mj_setState(m, d, np.array(st["mj_state"], np.float64), spec)
        self._c_qpos, self._c_qvel, self._c_warm = (np.array(st[k]) for k in ("c_qpos", "c_qvel", "c_warm"))
        self._c_time = float(st["c_time"])
        self._c_state = BodyStates(*(np.array(st[k]) for k in ("c_center", "c_quat", "c_vel", "c_omega")))
        self._paused = bool(st["paused"])
        self.substeps = int(st["substeps"])
        self._contact_load = (np.array(st["contact_force"]), np.array(st["contact_torque"]))
        self._report = {k[len("report/"):]: np.array(v) for k, v in st.items() if k.startswith("report/")}
        self._friction = {int(k): float(v) for k, v in zip(st["friction_id"], st["friction"], strict=True)}
        if self.contacts is not None:
            self.contacts.load_state_dict({k[len("contacts/"):]: v for k, v in st.items()
                                           if k.startswith("contacts/")})
        self._derived()  # what an advance leaves (positions, sites, tendon lengths), for outputs

    def summary(self) -> str:
        assert self.system is not None and self.model is not None
        m = self.model
        lines = [f"Multibody engine: {self.name} v{self.version} (integrator {self.integrator}; "
                 f"{m.nbody - 1} bodies, {m.njnt} joints, {m.nv} DOF, {m.ntendon} tendons, {m.neq} equality "
                 "constraints)"]
        if self.contacts is not None:
            lines.append("  " + self.contacts.summary())
        for lk in self.system.links:
            lines.append(f"  link {lk.name!r}: {lk.kind}")
        lines.extend(f"  warning: {w}" for w in self.warnings)
        return "\n".join(lines)
