"""The facts every layer shares: the robot's frames, its free-flyer sizes, gravity.

One home for each, so that a module asks for ``SOLES`` or ``FREE_FLYER_NQ`` instead of writing
``("left_sole", "right_sole")`` or a bare ``7``.
"""

from __future__ import annotations

GRAVITY = 9.81
"""The magnitude of gravity, m/s², along −z of the world."""

FREE_FLYER_NQ = 7
"""Configuration entries of the floating base in Pinocchio's ``q``: position, then the
orientation's quaternion (x, y, z, w); the joints follow, ``q[FREE_FLYER_NQ:]``."""

FREE_FLYER_NV = 6
"""Velocity entries of the floating base in Pinocchio's ``v`` (linear, then angular, in the base
frame); the joints follow, ``v[FREE_FLYER_NV:]``."""

HANDS = ("left_hand", "right_hand")
"""The hand task frames: the centre of the base of each palm (§III)."""

SOLES = ("left_sole", "right_sole")
"""The feet's contact frames, on each sole's contact face, in the order results are given."""

WAIST = "waist"
"""The frame of the waist-height task of §III-A (the URDF root)."""

CHEST = "chest"
"""The frame pushes act on."""

LEFT_ARM_JOINTS = ("l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow")
"""The left arm's joints that §IV-A watches against their limits (Fig. 3(c))."""
