"""Run the drawing commands of a case on the lattice (GenCase's job), producing a :class:`Drawing`."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy import ndimage

from sphlink.case.commands import Command
from sphlink.case.geometry.canvas import EPS, Canvas
from sphlink.case.geometry.shapes import Beach, Box, Cylinder, Points, Prism, Shape, Sphere
from sphlink.case.geometry.stl import read_stl_shape
from sphlink.case.model import Case
from sphlink.errors import CaseError

__all__ = ["Drawing", "DrawnShape", "draw"]


@dataclass
class DrawnShape:
    """A shape as drawn: its mk code (0 = void), the particles it set, its command and mesh."""

    shape: Shape
    mk: int
    count: int
    command: Command
    shapeout: str | None = None


@dataclass
class Drawing:
    canvas: Canvas
    shapes: list[DrawnShape] = field(default_factory=list)
    shapeouts: list[tuple[str, list[DrawnShape]]] = field(default_factory=list)
    messages: list[str] = field(default_factory=list)


def _err(cmd: Command, msg: str) -> CaseError:
    return CaseError(msg, file=cmd.where.file, line=cmd.where.line, element=cmd.where.element)


def _rotation(ang_deg: float, axis: tuple[float, float, float]) -> np.ndarray:
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    th = math.radians(ang_deg)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    r = np.eye(3) + math.sin(th) * k + (1 - math.cos(th)) * (k @ k)
    m = np.eye(4)
    m[:3, :3] = r
    return m


class _Drawer:
    def __init__(self, case: Case) -> None:
        self.case = case
        try:
            self.canvas = Canvas(case.definition)
        except ValueError as exc:
            raise CaseError(str(exc), file=case.path) from None
        self.dp = case.definition.dp
        self.code = 0  # current mk code, 0 = void
        self.drawmode = "full"
        self.matrix = np.eye(4)
        self.saved: list[np.ndarray] = []
        self.out = Drawing(self.canvas)
        self.pending: list[DrawnShape] = []

    def set_mk(self, cmd: Command, bound: bool) -> None:
        mkc = self.case.mkconfig
        mk = cmd.params["mk"]
        limit = mkc.boundcount if bound else mkc.fluidcount
        if mk >= limit:
            what = "boundcount" if bound else "fluidcount"
            raise _err(cmd, f"mk={mk} is beyond mkconfig {what}={limit} (valid: 0..{limit - 1})")
        self.code = mkc.mk_of_bound(mk) if bound else mkc.mk_of_fluid(mk)

    def paint(self, cmd: Command, shape: Shape) -> None:
        lo, hi = shape.world_bounds(self.dp)
        sl = self.canvas.index_range(lo, hi)
        count = 0
        if sl is not None:
            world = self.canvas.node_coords(sl)
            inv = np.linalg.inv(shape.matrix)
            local = world @ inv[:3, :3].T + inv[:3, 3]
            try:
                mask = shape.select(local, self.dp, self.drawmode)
            except ValueError as exc:
                raise _err(cmd, str(exc)) from None
            count = self.canvas.paint(sl, mask, self.code)
        ds = DrawnShape(shape, self.code, count, cmd)
        self.out.shapes.append(ds)
        self.pending.append(ds)
        if count == 0:
            self.out.messages.append(f"{cmd.where.file}:{cmd.where.line}: <{cmd.name}> drew no particle "
                                     "(outside the domain or thinner than dp)")

    def fill(self, cmd: Command, box: tuple[np.ndarray, np.ndarray] | None) -> None:
        modes = cmd.params["modefill"]
        if "border" in modes:
            raise _err(cmd, "modefill border is not supported by this version")
        seed_w = self.matrix[:3, :3] @ np.asarray(cmd.params["seed"]) + self.matrix[:3, 3]
        idx = self.canvas.nearest_index(tuple(seed_w))
        if idx is None:
            raise _err(cmd, f"the seed point {tuple(float(v) for v in seed_w)} lies outside the domain")
        codes = self.canvas.code
        fc = self.case.mkconfig.fluidcount
        fillable = np.zeros(codes.shape, dtype=bool)
        if "void" in modes:
            fillable |= codes == 0
        if "fluid" in modes:
            fillable |= (codes > 0) & (codes <= fc)
        if "bound" in modes:
            fillable |= codes > fc
        if box is not None:
            corners = np.array([[x, y, z] for x in (box[0][0], box[1][0]) for y in (box[0][1], box[1][1])
                                for z in (box[0][2], box[1][2])])
            w = corners @ self.matrix[:3, :3].T + self.matrix[:3, 3]
            lo, hi = w.min(0), w.max(0)
            e = EPS * self.dp
            limit = np.zeros(codes.shape, dtype=bool)
            sl = self.canvas.index_range(lo, hi)
            if sl is not None:
                pts = self.canvas.node_coords(sl)
                inside = np.all((pts >= lo - e) & (pts <= hi + e), axis=1)
                limit[sl] = inside.reshape(limit[sl].shape)
            fillable &= limit
        if not fillable[idx]:
            raise _err(cmd, "the seed point is not on a fillable node "
                       f"(modefill {'|'.join(sorted(modes))}): nothing would be filled")
        labels, _ = ndimage.label(fillable)
        region = labels == labels[idx]
        codes[region] = self.code
        ds = DrawnShape(Points(points=np.array([seed_w])), self.code, int(region.sum()), cmd)
        self.out.shapes.append(ds)

    def run(self) -> Drawing:
        for cmd in self.case.commands:
            p = cmd.params
            name = cmd.name
            if name == "setmkfluid":
                self.set_mk(cmd, bound=False)
            elif name == "setmkbound":
                self.set_mk(cmd, bound=True)
            elif name == "setmkvoid":
                self.code = 0
            elif name == "setdrawmode":
                self.drawmode = p["mode"]
            elif name == "move":
                t = np.eye(4)
                t[:3, 3] = p["v"]
                self.matrix = self.matrix @ t
            elif name == "scale":
                self.matrix = self.matrix @ np.diag([*p["v"], 1.0])
            elif name == "rotate":
                self.matrix = self.matrix @ _rotation(p["ang"], p["axis"])
            elif name == "matrixreset":
                self.matrix = np.eye(4)
            elif name == "matrixsave":
                self.saved.append(self.matrix.copy())
            elif name == "matrixload":
                if not self.saved:
                    raise _err(cmd, "matrixload without a previous matrixsave")
                self.matrix = self.saved.pop()
            elif name == "drawbox":
                self.paint(cmd, Box(matrix=self.matrix.copy(), lo=np.array(p["pmin"]), hi=np.array(p["pmax"]),
                                    fill=p["fill"]))
            elif name == "drawcylinder":
                self.paint(cmd, Cylinder(matrix=self.matrix.copy(), p1=np.array(p["p1"]), p2=np.array(p["p2"]),
                                         radius=p["radius"], mask=p["mask"]))
            elif name == "drawsphere":
                self.paint(cmd, Sphere(matrix=self.matrix.copy(), center=np.array(p["center"]),
                                       radius=p["radius"]))
            elif name == "drawprism":
                self.paint(cmd, Prism(np.array(p["points"]), p["mask"], self.matrix.copy()))
            elif name == "drawbeach":
                d = self.case.definition
                self.paint(cmd, Beach(matrix=self.matrix.copy(), points=np.array(p["points"], dtype=float),
                                      mask=p["mask"], ymin=d.pointmin[1], ymax=d.pointmax[1]))
            elif name in ("drawpoint", "drawpoints"):
                self.paint(cmd, Points(matrix=self.matrix.copy(), points=np.array(p["points"], dtype=float)))
            elif name == "drawfilestl":
                try:
                    shape = read_stl_shape(p["file"], p["transform"], p["autofill"], self.matrix.copy())
                except ValueError as exc:
                    raise _err(cmd, str(exc)) from None
                self.paint(cmd, shape)
            elif name == "fillbox":
                self.fill(cmd, (np.array(p["pmin"]), np.array(p["pmax"])))
            elif name == "fillpoint":
                self.fill(cmd, None)
            elif name == "shapeout":
                self.out.shapeouts.append((p["file"], [s for s in self.pending if s.mk != 0]))
                if p["reset"]:
                    self.pending = []
            elif name == "printf":
                self.out.messages.append(p["text"])
            elif name == "setshapemode":
                pass
            else:  # pragma: no cover - commands are validated when read
                raise _err(cmd, "command not handled")
        return self.out


def draw(case: Case) -> Drawing:
    """Execute the case's drawing commands; returns the filled canvas and the drawn shapes."""
    return _Drawer(case).run()
