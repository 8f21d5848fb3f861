"""sphlink.post.plot: the PNGs of the bundled examples exist and are not blank (read back with matplotlib)."""

from pathlib import Path

import numpy as np
import pytest

from sphlink.case import load_case
from sphlink.post.plot import plot_run
from sphlink.run import Simulation

ROOT = Path(__file__).resolve().parents[2]
FLOATING = ROOT / "examples" / "floating2d" / "CaseFloatingBox2D_Def.xml"
DAMBREAK = ROOT / "tests" / "data" / "gauges" / "CaseDambreakGauges2D_Def.xml"  # the dam break with 4 gauges


def _run(tmp_path_factory, name, case, tmax, tout):
    out = tmp_path_factory.mktemp(name)
    with Simulation(case, out, tmax=tmax, tout=tout, threads=1, checkpoint_every=None) as sim:
        sim.run(progress=False)
    return out


@pytest.fixture(scope="module")
def floating_run(tmp_path_factory):
    return _run(tmp_path_factory, "plotfloat", FLOATING, 0.06, 0.02)


@pytest.fixture(scope="module")
def dambreak_run(tmp_path_factory):
    return _run(tmp_path_factory, "plotdam", load_case(DAMBREAK, dp=0.04), 0.1, 0.02)


def _check_png(path: Path) -> None:
    import matplotlib.image as mpimg

    img = mpimg.imread(path)
    assert img.shape[0] >= 300 and img.shape[1] >= 600, img.shape
    rgb = img[..., :3]
    assert rgb.var() > 0
    h, w = rgb.shape[:2]
    # the plotting area of the first axes (upper left part of the figure) has more than one colour
    area = rgb[int(0.1 * h):int(0.3 * h), int(0.15 * w):int(0.9 * w)].reshape(-1, 3)
    assert len(np.unique(np.round(area, 2), axis=0)) > 2


def test_floating_example_plots(floating_run, tmp_path):
    paths = plot_run(floating_run, tmp_path, pdf=True, progress=False)
    names = sorted(p.name for p in paths)
    assert names == sorted(["Run_dt.png", "Run_dt.pdf", "Energy.png", "Energy.pdf", "Floating_mk1.png",
                            "Floating_mk1.pdf"])
    for p in paths:
        assert p.stat().st_size > 1000
        if p.suffix == ".png":
            _check_png(p)


def test_dambreak_plots_gauges(dambreak_run):
    paths = plot_run(dambreak_run, energy=False, progress=False)
    names = {p.name for p in paths}
    assert "Run_dt.png" in names and "Energy.png" not in names
    gauges = {p.stem for p in dambreak_run.glob("Gauges*_*.csv")}
    assert gauges and {f"{g}.png" for g in gauges} <= names
    assert all(p.parent == dambreak_run / "plots" for p in paths)
    for p in paths:
        _check_png(p)


def test_axis_labels_have_units(floating_run, tmp_path, monkeypatch):
    """Every axes of every figure has a y label with a unit in brackets, the bottom one "time [s]"; each figure
    has a title; none stays open (Agg, closed after saving)."""
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    seen = []
    orig = Figure.savefig

    def record(self, fname, *a, **k):
        seen.append((Path(fname).name, self.get_suptitle(), [(ax.get_xlabel(), ax.get_ylabel()) for ax in self.axes]))
        return orig(self, fname, *a, **k)

    monkeypatch.setattr(Figure, "savefig", record)
    plot_run(floating_run, tmp_path, progress=False)
    assert [s[0] for s in seen] == ["Run_dt.png", "Energy.png", "Floating_mk1.png"]
    for _, title, labels in seen:
        assert title
        assert all("[" in y and "]" in y for _, y in labels)
        assert labels[-1][0] == "time [s]"
    assert not plt.get_fignums()
