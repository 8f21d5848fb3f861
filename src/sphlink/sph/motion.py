"""Prescribed motion of moving boundaries: the provider protocol and 4x4 matrix helpers (sph.md 1.15).

A provider returns, for a step from ``t`` to ``t + dt``, one ``(mk, matrix)`` pair per moving object: the mk
values of its particles and the 4x4 homogeneous matrix mapping their positions at t to positions at t+dt.
The solver applies it to the moving particles of those mk after the step update and sets their velocity to
``(x_new - x_old)/dt`` (y kept in 2-D). Moving particles of an object absent from the list do not move and
get zero velocity, as in DualSPHysics.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np


class MotionProvider(Protocol):
    """Source of moving-boundary displacements (for example the case's ``<motion>`` section)."""

    def transforms(self, t: float, dt: float) -> list[tuple[np.ndarray, np.ndarray]]:
        """Displacements of the moving objects from ``t`` to ``t + dt`` [s].

        Returns:
            A list of ``(mk, matrix)``: ``mk`` (k,) int array of the object's mk values and ``matrix``
            (4, 4) float64 homogeneous transform applied to positions [m].
        """
        ...


def translation_matrix(d: np.ndarray | tuple[float, float, float]) -> np.ndarray:
    """4x4 matrix of the translation ``d`` (3,) [m]."""
    m = np.eye(4)
    m[:3, 3] = np.asarray(d, np.float64)
    return m


def rotation_matrix(axis_point: np.ndarray | tuple[float, float, float],
                    axis_dir: np.ndarray | tuple[float, float, float], angle: float) -> np.ndarray:
    """4x4 matrix of a rotation by ``angle`` [rad] about the axis through ``axis_point`` along ``axis_dir``.

    The rotation is right-handed about ``axis_dir`` (Rodrigues' formula).
    """
    u = np.asarray(axis_dir, np.float64)
    norm = np.linalg.norm(u)
    if not norm > 0:
        raise ValueError("axis_dir must be a non-zero vector")
    u = u / norm
    c, s = np.cos(angle), np.sin(angle)
    ux = np.array([[0.0, -u[2], u[1]], [u[2], 0.0, -u[0]], [-u[1], u[0], 0.0]])
    r = c * np.eye(3) + s * ux + (1.0 - c) * np.outer(u, u)
    p = np.asarray(axis_point, np.float64)
    m = np.eye(4)
    m[:3, :3] = r
    m[:3, 3] = p - r @ p
    return m
