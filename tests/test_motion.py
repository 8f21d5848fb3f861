"""Prescribed motion (<motion>): poses against the analytic laws of each movement type."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import write_case

from sphlink.case import load_case
from sphlink.motion import CaseMotion

BODY = ('<setmkbound mk="10" /><drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" />'
        '<size x="0.2" y="0.2" z="0.2" /></drawbox>')


def motion_of(tmp_path, motion_xml: str) -> CaseMotion:
    case = load_case(write_case(tmp_path, BODY, extra_casedef=f"<motion>{motion_xml}</motion>"))
    return CaseMotion(case)


def apply(m: np.ndarray, p) -> np.ndarray:
    return m[:3, :3] @ np.asarray(p, float) + m[:3, 3]


def test_rect_chain_with_loop_and_finish(tmp_path):
    cm = motion_of(tmp_path, """<objreal ref="10"><begin mov="1" start="0.5" finish="2.7" />
      <mvrect id="1" duration="0.5" next="2"><vel x="1" y="0" z="0" /></mvrect>
      <mvrect id="2" duration="0.5" next="1"><vel x="-1" y="0" z="2" /></mvrect></objreal>""")
    mk = cm.mks[0]
    assert apply(cm.pose(mk, 0.3), [0, 0, 0]) == pytest.approx([0, 0, 0])
    assert apply(cm.pose(mk, 0.75), [0, 0, 0]) == pytest.approx([0.25, 0, 0])
    assert apply(cm.pose(mk, 1.25), [0, 0, 0]) == pytest.approx([0.25, 0, 0.5])
    assert apply(cm.pose(mk, 2.25), [0, 0, 0]) == pytest.approx([0.25, 0, 1.5])
    assert apply(cm.pose(mk, 5.0), [0, 0, 0]) == pytest.approx(apply(cm.pose(mk, 2.7), [0, 0, 0]))
    # going back in time recomputes from the start
    assert apply(cm.pose(mk, 0.75), [0, 0, 0]) == pytest.approx([0.25, 0, 0])


def test_rectace_continues_velocity_and_sinusoid(tmp_path):
    cm = motion_of(tmp_path, """<objreal ref="10"><begin mov="1" start="0" />
      <mvrect id="1" duration="1" next="2"><vel x="2" y="0" z="0" /></mvrect>
      <mvrectace id="2" duration="1" next="3"><ace x="-1" y="0" z="0" /></mvrectace>
      <mvrectsinu id="3" duration="-1" anglesunits="degrees"><freq x="0.5" y="0" z="0" />
        <ampl x="0.1" y="0" z="0" /><phase x="90" y="0" z="0" /></mvrectsinu></objreal>""")
    mk = cm.mks[0]
    x2 = 2 + 2 * 1 - 0.5  # after the acceleration phase
    assert apply(cm.pose(mk, 2.0), [0, 0, 0])[0] == pytest.approx(x2)
    t = 2.7
    expected = x2 + 0.1 * math.sin(2 * math.pi * 0.5 * (t - 2) + math.pi / 2) - 0.1
    assert apply(cm.pose(mk, t), [0, 0, 0])[0] == pytest.approx(expected)


def test_rotation_and_transform_step(tmp_path):
    cm = motion_of(tmp_path, """<objreal ref="10"><begin mov="1" start="0" />
      <mvrot id="1" duration="-1" anglesunits="degrees"><vel ang="90" />
      <axisp1 x="1" y="0" z="0" /><axisp2 x="1" y="1" z="0" /></mvrot></objreal>""")
    mk = cm.mks[0]
    # after 1 s, a 90 degree rotation about the line x=1, z=0 parallel to y
    assert apply(cm.pose(mk, 1.0), [2, 0, 0]) == pytest.approx([1, 0, -1], abs=1e-12)
    (mks, m), = cm.transforms(0.5, 0.5)
    assert list(mks) == [mk]
    p_half = apply(cm.pose(mk, 0.5), [2, 0, 0])
    assert apply(m, p_half) == pytest.approx([1, 0, -1], abs=1e-12)


def test_motion_from_file(tmp_path):
    (tmp_path / "mov.csv").write_text("time;x;z\n0;0;0\n1;1;0.5\n2;1;1\n")
    cm = motion_of(tmp_path, """<objreal ref="10"><begin mov="1" start="0" />
      <mvrectfile id="1" duration="-1"><file name="mov.csv" fields="3" fieldtime="0" fieldx="1" fieldz="2" />
      </mvrectfile></objreal>""")
    mk = cm.mks[0]
    assert apply(cm.pose(mk, 1.5), [0, 0, 0]) == pytest.approx([1, 0, 0.75])
    assert apply(cm.pose(mk, 9.0), [0, 0, 0]) == pytest.approx([1, 0, 1])
