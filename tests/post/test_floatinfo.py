"""sphlink.post.floatinfo (DualSPHysics' FloatingInfo) against the run's floatings.csv."""

from pathlib import Path

import numpy as np
import pytest

from sphlink.post.floatinfo import CSV_COLUMNS, INFO_FIELDS, floating_info, read_floatings_csv, write_floating_info
from sphlink.run import Simulation

FLOATING = Path(__file__).resolve().parents[2] / "examples" / "floating2d" / "CaseFloatingBox2D_Def.xml"


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("floatinfo")
    with Simulation(FLOATING, out, tmax=0.06, tout=0.02, threads=1, checkpoint_every=None) as sim:
        sim.run(progress=False)
    return out


def test_values_are_floatings_csv(run):
    raw = read_floatings_csv(run / "floatings.csv")
    info = floating_info(run)
    assert list(info) == [1]
    t = info[1]
    assert list(t.dtype.names) == INFO_FIELDS
    assert np.array_equal(t["time"], raw["time"]) and list(t["part"]) == [0, 1, 2, 3]
    for f, c in (("center", "center"), ("vel", "vel"), ("omega", "omega"), ("fluidforce", "fluidforce"),
                 ("fluidtorque", "fluidtorque")):
        for a in "xyz":
            assert np.array_equal(t[f"{f}_{a}"], raw[f"mk1_{c}{a}"])
    assert np.array_equal(t["pitch"], raw["mk1_pitch"])
    assert np.allclose(t["heave"], raw["mk1_centerz"] - raw["mk1_centerz"][0])
    assert t["heave"][-1] < 0  # the box sinks into the water
    assert np.allclose(t["ace_z"][1:], np.diff(raw["mk1_velz"]) / np.diff(raw["time"]))


def test_csv_names_and_columns(run, tmp_path):
    pytest.importorskip("pandas")
    info = floating_info(run, mkbound=1, as_frame=True, first=1)
    assert list(info[1]["part"]) == [1, 2, 3]
    paths = write_floating_info(info, tmp_path)
    assert [p.name for p in paths] == ["FloatingMotion_mk1.csv"]
    lines = paths[0].read_text().splitlines()
    head = lines[0].split(";")
    assert head == [CSV_COLUMNS[f] for f in INFO_FIELDS]
    assert head[2:5] == ["fvel.x [m/s]", "fvel.y [m/s]", "fvel.z [m/s]"] and "heave [m]" in head
    assert "fluidforcelin.z [N]" in head and "roll [deg]" in head and len(lines) == 4
    k = head.index("center.z [m]")
    assert float(lines[1].split(";")[k]) == pytest.approx(info[1]["center_z"].iloc[0], rel=1e-8)
    loads = write_floating_info(info, tmp_path / "loads", motion=False)
    assert "center.z [m]" not in loads[0].read_text().splitlines()[0]


def test_unknown_body(run):
    with pytest.raises(ValueError, match="not a floating body"):
        floating_info(run, mkbound=7)
    with pytest.raises(FileNotFoundError):
        floating_info(run / "particles")
