"""Variable time step of DualSPHysics (sph.md section 1.10, ``JSphCpu::DtVariable``).

``dt = CFL min(dt_f, dt_cv)`` with ``dt_f = sqrt(h/AceMax)`` (force criterion; gravity excluded) and
``dt_cv = h / (max(cs0, 10 VelMax) + h ViscDtMax)`` (Courant and viscous criterion). ``DtFixed`` replaces the
result; then ``dt = max(dt, DtMin)``. A NaN or infinite dt is an error.

References:
    Monaghan, J. J. & Kos, A. (1999). Solitary waves on a Cretan beach. J. Waterw. Port Coast. Ocean Eng.
    125, 145-155. doi:10.1061/(ASCE)0733-950X(1999)125:3(145)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The Courant term uses max(cs0, VELMAX_FACTOR * VelMax).
VELMAX_FACTOR = 10.0


@dataclass(frozen=True)
class DtTerms:
    """The terms of one time-step evaluation.

    Attributes:
        dt: the time step to use [s].
        dt_force: CFL * sqrt(h/AceMax) [s] (inf when AceMax = 0).
        dt_courant: CFL * h/(max(cs0, 10 VelMax) + h ViscDtMax) [s].
        adjusted: True if dt was raised to DtMin.
    """

    dt: float
    dt_force: float
    dt_courant: float
    adjusted: bool


def variable_dt(*, h: float, cs0: float, cfl: float, ace_max: float, vel_max: float, visc_dt_max: float,
                dt_min: float, dt_fixed: float = 0.0) -> DtTerms:
    """DualSPHysics' time step.

    Args:
        h: smoothing length [m].
        cs0: reference sound speed [m/s].
        cfl: CFL number [-].
        ace_max: max |ace| over fluid+floating particles, gravity excluded [m/s^2].
        vel_max: max |v| over fluid+floating (or all) particles [m/s].
        visc_dt_max: max over all particles of v_ab.r_ab/(r^2+eta^2) [1/s].
        dt_min: minimum time step [s].
        dt_fixed: fixed time step, 0 for variable [s].

    Returns:
        The :class:`DtTerms`; ``dt`` is NaN or infinite only if the inputs were (the caller raises).
    """
    dt_force = math.sqrt(h / ace_max) if ace_max > 0 else math.inf
    if math.isnan(ace_max):
        dt_force = math.nan
    dt_courant = h / (max(cs0, VELMAX_FACTOR * vel_max) + h * visc_dt_max)
    if math.isnan(vel_max) or math.isnan(visc_dt_max):
        dt_courant = math.nan
    dt = cfl * min(dt_force, dt_courant)
    if math.isnan(dt_force) or math.isnan(dt_courant):
        dt = math.nan
    if dt_fixed > 0:
        dt = dt_fixed
    adjusted = False
    if dt < dt_min:
        dt = dt_min
        adjusted = True
    return DtTerms(dt=dt, dt_force=cfl * dt_force, dt_courant=cfl * dt_courant, adjusted=adjusted)
