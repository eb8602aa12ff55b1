"""Object kinematics from a sampled trajectory (plan-format rule 5).

Second derivatives are backward differences with the object at rest before the
first step (c[-1] = c[-2] = c[0]), the scheme the paper uses (Sec. VI) and the one
`vimiqp verify` checks. Positions are world-frame metres, angles radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vimiqp.geometry.polygons import rotation


@dataclass(frozen=True)
class Kinematics:
    """Per-step centre of mass (T x 2, m), its acceleration (m/s^2) and angular acceleration."""

    com: np.ndarray
    acceleration: np.ndarray
    angular_acceleration: np.ndarray


def backward_second_difference(values: np.ndarray, dt: float) -> np.ndarray:
    """(v[t] - 2 v[t-1] + v[t-2]) / dt^2 with v[-1] = v[-2] = v[0] (at rest before t=0)."""
    padded = np.concatenate([values[:1], values[:1], values], axis=0)
    return (padded[2:] - 2 * padded[1:-1] + padded[:-2]) / dt**2


def backward_velocity(points: np.ndarray, dt: float) -> np.ndarray:
    """(p[t] - p[t-1]) / dt with p[-1] = p[0]: the velocity arriving at each step."""
    padded = np.concatenate([points[:1], points], axis=0)
    return (padded[1:] - padded[:-1]) / dt


def com_positions(poses: np.ndarray, com_body: tuple[float, float]) -> np.ndarray:
    """World centre of mass (T x 2) for poses (T x 3) of the body origin."""
    return np.array([p[:2] + rotation(p[2]) @ np.asarray(com_body) for p in poses])


def object_kinematics(poses: np.ndarray, com_body: tuple[float, float], dt: float) -> Kinematics:
    """Kinematics of a trajectory of poses (T x 3: x, y, theta)."""
    com = com_positions(poses, com_body)
    return Kinematics(
        com=com,
        acceleration=backward_second_difference(com, dt),
        angular_acceleration=backward_second_difference(poses[:, 2], dt),
    )


def body_points_world(body: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """World positions (T x N x 2) of body-frame points (N x 2) along the trajectory."""
    out = np.empty((len(poses), len(body), 2))
    for t, (x, y, theta) in enumerate(poses):
        out[t] = body @ rotation(theta).T + (x, y)
    return out
