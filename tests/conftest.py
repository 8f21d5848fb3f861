"""Shared fixtures: paths to the project's test data and to ../shared/data (optional)."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared" / "data"
EXAMPLES = SHARED / "dualsphysics_examples"


@pytest.fixture
def shared_examples() -> Path:
    """DualSPHysics examples in ../shared/data; tests using them skip when the folder is absent."""
    if not EXAMPLES.is_dir():
        pytest.skip(f"reference data not available: {EXAMPLES} (clone the steering repo beside the project)")
    return EXAMPLES


def write_case(tmp_path: Path, body: str, execution: str = "", name: str = "Case_Def.xml",
               dp: float = 0.1, pmin=(-1, -1, -1), pmax=(3, 3, 3), extra_casedef: str = "") -> Path:
    """Write a minimal case with the given <mainlist> body; returns its path."""
    text = f"""<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>
  <constantsdef><gravity x="0" y="0" z="-9.81" /><coefh value="1.0" /></constantsdef>
  <mkconfig boundcount="240" fluidcount="9" />
  <geometry>
    <definition dp="{dp}">
      <pointmin x="{pmin[0]}" y="{pmin[1]}" z="{pmin[2]}" />
      <pointmax x="{pmax[0]}" y="{pmax[1]}" z="{pmax[2]}" />
    </definition>
    <commands><mainlist>
{body}
    </mainlist></commands>
  </geometry>
{extra_casedef}
</casedef>
<execution>{execution}<parameters>
  <parameter key="Visco" value="0.01" /><parameter key="TimeMax" value="1" /><parameter key="TimeOut" value="0.1" />
</parameters></execution></case>
"""
    p = tmp_path / name
    p.write_text(text)
    return p
