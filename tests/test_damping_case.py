"""``<special><damping>`` from the case file to the run: reading (good and bad), the solver rows, the effect."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from sphlink.case import generate, load_case
from sphlink.cli import cli
from sphlink.errors import CaseError
from sphlink.run import Simulation, sph_config

ROOT = Path(__file__).resolve().parents[1]
BASE = ROOT / "tests" / "cases" / "base_ok.xml"
DAMBREAK = ROOT / "examples" / "dambreak2d" / "CaseDambreak2D_Def.xml"

ZONES = """
        <special>
            <damping>
                <dampingzone>
                    <limitmin x="4" y="0" z="0" />
                    <limitmax x="4.5" y="0" z="0" />
                    <overlimit value="1" />
                    <redumax value="10" />
                    <factorxyz x="1" y="1" z="0.5" />
                    <domain zmin="-1.2" zmax="0">
                        <point1 x="5" y="2" /><point2 x="10" y="2" /><point3 x="10" y="8" /><point4 x="5" y="8" />
                    </domain>
                </dampingzone>
                <dampingbox>
                    <directions value="all,-top,-left,-bottom" />
                    <limitmin><pointini x="0" y="1" z="0" /><pointend x="5" y="3" z="2" /></limitmin>
                    <limitmax><pointini x="0" y="0" z="0" /><pointend x="8" y="4" z="2" /></limitmax>
                    <overlimit value="1" />
                </dampingbox>
                <dampingcylinder active="false">
                    <point1 x="0" y="0" z="0" /><point2 x="0" y="0" z="2" />
                    <limitmin radius="5" /><limitmax radius="8" />
                </dampingcylinder>
                <dampingcylinder>
                    <point1 x="0" y="0" z="0" /><point2 x="0" y="0" z="2" />
                    <limitmin radius="5" /><limitmax radius="8" />
                    <redumax value="20" />
                </dampingcylinder>
                <_dampingzone />
            </damping>
        </special>
"""


def _case(tmp_path: Path, special: str, base: Path = BASE) -> Path:
    text = base.read_text()
    text = text.replace("    <execution>\n", "    <execution>" + special, 1)
    out = tmp_path / base.name
    out.write_text(text)
    return out


def test_damping_zones_are_read(tmp_path):
    case = load_case(_case(tmp_path, ZONES))
    blk = case.special_block("damping")
    assert blk.runs
    plane, box, cyl = blk.parsed
    assert plane.limitmax == (4.5, 0.0, 0.0) and plane.overlimit == 1.0 and plane.factorxyz == (1.0, 1.0, 0.5)
    assert plane.domain == (-1.2, 0.0, ((5.0, 2.0), (10.0, 2.0), (10.0, 8.0), (5.0, 8.0)))
    assert box.directions == {"right", "front", "back"} and box.redumax == 10.0
    assert box.limitmin == ((0.0, 1.0, 0.0), (5.0, 3.0, 2.0))
    assert cyl.redumax == 20.0 and cyl.limitmax == 8.0 and cyl.overlimit == 0.0
    cfg = sph_config(case, generate(case))
    assert len(cfg.damping) == 3
    res = CliRunner().invoke(cli, ["check", str(tmp_path / BASE.name)])
    assert res.exit_code == 0 and "3 damping zones (plane, box, cylinder) [runs]" in res.output, res.output


@pytest.mark.parametrize("zone, message", [
    ("<dampingzone><limitmin x='1' y='0' z='0' /><limitmax x='1' y='0' z='0' /></dampingzone>", "must differ"),
    ("<dampingzone><limitmin x='1' y='0' z='0' /></dampingzone>", "missing required element <limitmax>"),
    ("<dampingzone><limitmin x='1' y='0' z='0' /><limitmax x='2' y='0' z='0' /><redumx value='3' /></dampingzone>",
     "did you mean <redumax>"),
    ("<dampingbox><directions value='top,sideways' /><limitmin><pointini x='0' y='0' z='0' />"
     "<pointend x='1' y='1' z='1' /></limitmin><limitmax><pointini x='0' y='0' z='0' /><pointend x='2' y='2' z='2' />"
     "</limitmax></dampingbox>", "'sideways' is not one of"),
    ("<dampingbox><limitmin><pointini x='0' y='0' z='0' /><pointend x='3' y='1' z='1' /></limitmin><limitmax>"
     "<pointini x='0' y='0' z='0' /><pointend x='2' y='2' z='2' /></limitmax></dampingbox>", "is not inside"),
    ("<dampingbox><directions value='-all' /><limitmin><pointini x='0' y='0' z='0' /><pointend x='1' y='1' z='1' />"
     "</limitmin><limitmax><pointini x='0' y='0' z='0' /><pointend x='2' y='2' z='2' /></limitmax></dampingbox>",
     "leaves no side active"),
    ("<dampingcylinder><point1 x='0' y='0' z='0' /><point2 x='0' y='0' z='1' /><limitmin radius='3' />"
     "<limitmax radius='2' /></dampingcylinder>", "smaller than limitmin"),
    ("<dampingzone><limitmin x='1' y='0' z='0' /><limitmax x='2' y='0' z='0' /><overlimit value='-1' />"
     "</dampingzone>", "must be >= 0"),
    ("<dampingsphere />", "unknown element inside <damping>"),
])
def test_bad_damping_zones_name_file_and_line(tmp_path, zone, message):
    path = _case(tmp_path, f"\n        <special>\n            <damping>\n{zone}\n            </damping>\n"
                           "        </special>\n")
    with pytest.raises(CaseError, match=message) as exc:
        load_case(path)
    assert exc.value.file == str(path) and exc.value.line is not None


def _front(sim: Simulation) -> float:
    st = sim.solver.state
    return float(st.pos[st.ptype == 3, 0].max())


def test_a_damping_zone_slows_the_dam_break_front(tmp_path):
    """The dam-break surge enters a zone from x = 1.2 m (maximum reduction from 1.6 m): by t = 0.5 s its
    front is held back against the run without the zone, which is identical up to the zone."""
    zone = """
        <special>
            <damping>
                <dampingzone>
                    <limitmin x="1.2" y="0" z="0" />
                    <limitmax x="1.6" y="0" z="0" />
                    <overlimit value="5" />
                    <redumax value="40" />
                </dampingzone>
            </damping>
        </special>
"""
    fronts = {}
    for name, special in (("free", ""), ("damped", zone)):
        d = tmp_path / name
        d.mkdir()
        with Simulation(load_case(_case(d, special, DAMBREAK), dp=0.04), None, tmax=0.5) as sim:
            sim.run(until=0.12, progress=False)
            early = sim.solver.state.sorted_by_idp()
            sim.run(progress=False)
            fronts[name] = (_front(sim), early)
    (x_free, early_free), (x_damped, early_damped) = fronts["free"], fronts["damped"]
    assert early_free.pos[early_free.ptype == 3, 0].max() < 1.2  # the surge has not reached the zone yet
    assert np.array_equal(early_free.pos, early_damped.pos)
    assert x_free > 1.9 and x_damped < x_free - 0.3, (x_free, x_damped)
