"""Device selection: ``Simulation(device=...)`` and ``sphlink run --device`` (no GPU needed)."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from sphlink.cli import cli
from sphlink.errors import DeviceError
from sphlink.run import Simulation
from sphlink.sph.gpu._device import cuda_available

ROOT = Path(__file__).resolve().parents[2]
CASE = ROOT / "examples/dambreak2d/CaseDambreak2D_Def.xml"

no_gpu = pytest.mark.skipif(cuda_available(), reason="a CUDA device is present: --device gpu works here")


def test_unknown_device_lists_the_choices():
    with pytest.raises(ValueError, match=r"device='tpu' is not valid; allowed values: cpu, gpu"):
        Simulation(CASE, None, device="tpu")


@no_gpu
def test_gpu_without_cuda_is_a_clear_error():
    with pytest.raises(DeviceError, match=r"--device gpu: no CUDA-capable NVIDIA GPU or driver .*--device cpu"):
        Simulation(CASE, None, device="gpu")


@no_gpu
def test_cli_gpu_without_cuda_exits_2_with_one_line(tmp_path):
    res = CliRunner().invoke(cli, ["run", str(CASE), "-o", str(tmp_path / "out"), "--device", "gpu",
                                   "--no-progress"])
    assert res.exit_code == 2, res.output
    lines = [ln for ln in res.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and "no CUDA-capable NVIDIA GPU" in lines[0], res.output
    assert "Traceback" not in res.output
