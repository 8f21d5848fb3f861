"""The wave-paddle definitions the run-time wave code consumes (re-exported from :mod:`sphlink.case.wavepaddles`).

The ``<special><wavepaddles>`` XML is read by :mod:`sphlink.case` (the only package that reads case XML) into
these frozen dataclasses; :mod:`sphlink.waves` only uses them.
"""

from sphlink.case.wavepaddles import (
    AwasDef,
    FileData,
    PaddleDef,
    SaveMotion,
    SaveSerie,
    SolitaryDef,
    SolitaryWave,
    SpectrumDef,
)

__all__ = ["SaveMotion", "SaveSerie", "AwasDef", "SpectrumDef", "FileData", "PaddleDef", "SolitaryDef",
           "SolitaryWave"]
