"""Case definitions: DualSPHysics ``*_Def.xml`` -> validated, immutable :class:`Case`.

>>> from sphlink.case import load_case, generate
>>> case = load_case("CaseDambreak_Def.xml")
>>> particles = generate(case)
"""

from sphlink.case.model import Case
from sphlink.case.reader import case_name, load_case

__all__ = ["Case", "load_case", "case_name"]

from sphlink.case.particles import ParticleSet, generate  # noqa: E402

__all__ += ["ParticleSet", "generate"]
