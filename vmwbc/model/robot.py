"""The iCub model: a cleaned URDF, its Pinocchio model and the operational frames of the paper.

The paper controls a simulated iCub with 32 actuated degrees of freedom (§III, footnote 4).
This module loads that robot from the `icub-models` wheel and gives it the frames the tasks of
§III speak of: the centre of the base of each palm (``left_hand``, ``right_hand``), the soles
(``left_sole``, ``right_sole``) and the waist (``waist``).

The URDF it is built from is cleaned and cached by :mod:`vmwbc.model.urdf`.
"""

from __future__ import annotations

import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import icub_models
import numpy as np
import pinocchio as pin

from vmwbc.errors import VmwbcInputError, as_finite_array
from vmwbc.files import save_text
from vmwbc.frames import FREE_FLYER_NQ, FREE_FLYER_NV, SOLES
from vmwbc.model import urdf as urdf_module
from vmwbc.package_data import data_file, names

ROBOT_NAME = "iCubGazeboV2_5"
"""The icub-models robot of the paper: the 32-DoF iCub (legs, torso, arms to the wrist, neck)."""

URDF_FRAMES = {
    "left_hand": "l_hand",
    "right_hand": "r_hand",
    "left_sole": "l_sole",
    "right_sole": "r_sole",
    "waist": "root_link",
    "chest": "chest",
}
"""The URDF frame each operational frame is attached to (paper name -> URDF link).

``waist`` is the root link frame itself and ``chest`` the chest link's (where pushes land);
``left_hand`` and ``right_hand`` are the palm centres of :data:`PALM_CENTRE_OFFSETS`;
``left_sole`` and ``right_sole`` are ``l_sole`` and ``r_sole`` moved 10.5 mm down their z axis,
onto the face of the foot that touches the ground (see
:attr:`Robot.sole_corners`).
"""

PALM_CENTRE_OFFSETS = {
    "left_hand": np.array([0.05, 0.0, 0.0]),
    "right_hand": np.array([-0.05, 0.0, 0.0]),
}
"""Centre of the base of the palm in the URDF hand frame, in metres.

The hand frames ``l_hand``/``r_hand`` sit on the wrist yaw axis. Measured on the hand meshes,
each hand runs along its frame's x axis, from the wrist (x = 0) through the palm (``|x|`` from
0.01 to 0.08 m) to the finger tips (``|x|`` ≈ 0.15 m): towards +x for the left hand but towards
−x for the right one, the two URDF frames not being mirror images. The hand is thin along y, its
palm face (the thumb's side) at y ≈ −0.017 m, and wide along z (thumb at z ≈ 0.1 m). The authors'
controller put the hand task point 5 cm along the hand frame's x axis (docs/conventions.md): the
middle of the palm's length, on the wrist axis. The same 5 cm is kept here, towards the fingers
of each hand.
"""


def as_sized_vector(name: str, value: object, size: int, meaning: str) -> np.ndarray:
    """``value`` as a finite 1-D float array of ``size`` entries; ``meaning`` says what they are."""
    vector = as_finite_array(name, value, ndim=1)
    if vector.shape != (size,):
        raise VmwbcInputError(
            f"{name}: got an array of shape {vector.shape}, expected shape ({size},): {meaning}"
        )
    return vector


@dataclass
class Robot:
    """The iCub as a Pinocchio model with the paper's operational frames.

    The configuration is ``q = [p, quat, θ]`` (``nq = 39``): the waist position ``p`` in the
    world, its orientation as a unit quaternion ``(x, y, z, w)`` and the 32 joint angles ``θ`` in
    :attr:`joint_names` order. The velocity is ``v = [v_b, ω_b, θ̇]`` (``nv = 38``): the linear
    velocity of the waist origin and the angular velocity of the waist, both expressed in the
    waist frame (Pinocchio's LOCAL convention), then the joint velocities.

    Attributes:
        name: the icub-models robot name.
        urdf_path: the cleaned URDF (all frames; the Pinocchio model is built from it).
        simulation_urdf_path: the lumped URDF, one link per moving body, for PyBullet.
        soles_urdf_path: the same, with the sole boxes as its only geometry (no visuals).
        model: the Pinocchio model, free-flyer base, with the operational frames added.
        data: a Pinocchio data for :attr:`model`, used by the helpers below.
        joint_names: the 32 actuated joints in Pinocchio's ``q[FREE_FLYER_NQ:]`` order.
        frame_ids: Pinocchio frame index of each operational frame (:data:`URDF_FRAMES`).
        sole_corners: per sole frame, the 4 corners of the foot's contact face in that frame,
            shape (4, 3), counter-clockwise seen from above, z = 0.
        effort_limit: joint torque limits, N·m, shape (32,).
        position_lower: joint lower limits, rad, shape (32,).
        position_upper: joint upper limits, rad, shape (32,).
        velocity_limit: joint velocity limits, rad/s, shape (32,).
    """

    name: str
    urdf_path: Path
    simulation_urdf_path: Path
    soles_urdf_path: Path
    model: pin.Model
    data: pin.Data
    joint_names: tuple[str, ...]
    frame_ids: dict[str, int]
    sole_corners: dict[str, np.ndarray]
    effort_limit: np.ndarray
    position_lower: np.ndarray
    position_upper: np.ndarray
    velocity_limit: np.ndarray

    @property
    def nq(self) -> int:
        """Size of the configuration q (7 for the free-flyer base + 32 joints)."""
        return self.model.nq

    @property
    def nv(self) -> int:
        """Size of the velocity v (6 for the free-flyer base + 32 joints)."""
        return self.model.nv

    @property
    def na(self) -> int:
        """Number of actuated joints, the size of the torque vector τ."""
        return len(self.joint_names)

    @property
    def total_mass(self) -> float:
        """Mass of the whole robot, kg."""
        return float(sum(inertia.mass for inertia in self.model.inertias))

    def as_configuration(self, q: object) -> np.ndarray:
        """``q`` checked to be a finite configuration vector of size :attr:`nq`."""
        return as_sized_vector("q", q, self.nq, "waist position, quaternion (x, y, z, w), joints")

    def as_velocity(self, v: object) -> np.ndarray:
        """``v`` checked to be a finite velocity vector of size :attr:`nv`."""
        return as_sized_vector("v", v, self.nv, "waist linear, angular velocity (local), joints")

    def as_torques(self, tau: object) -> np.ndarray:
        """``tau`` checked to be a finite torque vector of size :attr:`na`."""
        return as_sized_vector("tau", tau, self.na, "one torque per joint of Robot.joint_names")

    def frame_id(self, name: str) -> int:
        """Pinocchio index of the operational frame ``name`` (one of :attr:`frame_ids`)."""
        if name not in self.frame_ids:
            raise VmwbcInputError(
                f"frame: got {name!r}, expected one of {', '.join(self.frame_ids)}"
            )
        return self.frame_ids[name]

    def standing_configuration(self, posture: Mapping[str, float]) -> np.ndarray:
        """The configuration with joints at ``posture`` and the soles flat on the ground z = 0.

        Joints not named in ``posture`` are at 0. The waist is placed by forward kinematics:
        its orientation ``R_b = R_lᵀ`` makes the left sole frame (orientation ``R_l`` relative
        to the waist) coincide with the world axes, and its position puts the midpoint of the
        two sole origins at the world origin. The world x axis then points forward, y to the
        left, z up. The right sole is flat too when the posture is left/right symmetric.

        Args:
            posture: joint name -> angle in radians (see :func:`load_posture`).

        Returns:
            q, shape (nq,).
        """
        unknown = sorted(set(posture) - set(self.joint_names))
        if unknown:
            raise VmwbcInputError(
                f"posture: joint {unknown[0]!r} does not exist; the joints are "
                f"{', '.join(self.joint_names)}"
            )
        q = pin.neutral(self.model)
        for joint, angle in posture.items():
            angle = float(as_finite_array(joint, angle, ndim=0))
            q[FREE_FLYER_NQ + self.joint_names.index(joint)] = angle
        joints = q[FREE_FLYER_NQ:]
        outside = (joints < self.position_lower) | (joints > self.position_upper)
        if np.any(outside):
            i = int(np.argmax(outside))
            raise VmwbcInputError(
                f"posture: {self.joint_names[i]} at {np.degrees(joints[i]):.1f} deg is outside its "
                f"limits [{np.degrees(self.position_lower[i]):.1f}, "
                f"{np.degrees(self.position_upper[i]):.1f}] deg"
            )
        left = self.frame_placement(q, "left_sole")
        right = self.frame_placement(q, "right_sole")
        base_rotation = left.rotation.T
        q[:3] = -base_rotation @ (left.translation + right.translation) / 2.0
        q[3:7] = pin.Quaternion(base_rotation).coeffs()
        return q

    def frame_placement(self, q: np.ndarray, name: str) -> pin.SE3:
        """World placement ``oMf`` of the operational frame ``name`` at configuration ``q``."""
        frame = self.frame_id(name)
        pin.framesForwardKinematics(self.model, self.data, self.as_configuration(q))
        return pin.SE3(self.data.oMf[frame])

    def frame_position(self, q: np.ndarray, name: str) -> np.ndarray:
        """World position of the operational frame ``name`` at ``q``, shape (3,)."""
        return self.frame_placement(q, name).translation.copy()

    def center_of_mass(self, q: np.ndarray) -> np.ndarray:
        """World position of the robot's centre of mass at ``q``, shape (3,)."""
        return pin.centerOfMass(self.model, self.data, self.as_configuration(q)).copy()


def load_robot(name: str = ROBOT_NAME) -> Robot:
    """Load an icub-models robot, write its cleaned URDFs if needed and build its model.

    Args:
        name: an icub-models robot name; the paper's robot is :data:`ROBOT_NAME`.

    Returns:
        The robot, its Pinocchio model extended with the operational frames.
    """
    available = sorted(icub_models.get_robot_names())
    if name not in available:
        raise VmwbcInputError(
            f"robot name: got {name!r}, expected one of the icub-models robots: "
            f"{', '.join(available)}"
        )
    source = Path(icub_models.get_model_file(name)).read_text()
    files = urdf_module.cached_files(name, source)
    mesh_root = Path(icub_models.get_models_path()).parent.parent
    urdf = urdf_module.cleaned_urdf(ET.fromstring(source), mesh_root)
    if not files.cleaned.exists():
        save_text(files.cleaned, ET.tostring(urdf, encoding="unicode"))
    model = pin.buildModelFromUrdf(str(files.cleaned), pin.JointModelFreeFlyer())
    if not (files.lumped.exists() and files.soles.exists()):
        lumped = urdf_module.lumped_urdf(urdf, model)
        save_text(files.lumped, ET.tostring(lumped, "unicode"))
        save_text(files.soles, ET.tostring(urdf_module.soles_only(lumped), "unicode"))

    missing = [frame for frame in URDF_FRAMES.values() if not model.existFrame(frame)]
    if missing:
        raise VmwbcInputError(
            f"robot name: {name!r} has no frame {missing[0]!r}; vmwbc needs the frames "
            f"{', '.join(URDF_FRAMES.values())}"
        )
    sole_corners = {}
    offsets = dict(PALM_CENTRE_OFFSETS)
    for side in SOLES:
        corners = urdf_module.contact_face_corners(urdf, model, URDF_FRAMES[side])
        offsets[side] = np.array([0.0, 0.0, corners[0, 2]])
        sole_corners[side] = corners - offsets[side]
    frame_ids = {
        frame: _add_operational_frame(model, frame, URDF_FRAMES[frame], offsets.get(frame))
        for frame in URDF_FRAMES
    }
    return Robot(
        name=name,
        urdf_path=files.cleaned,
        simulation_urdf_path=files.lumped,
        soles_urdf_path=files.soles,
        model=model,
        data=model.createData(),
        joint_names=tuple(model.names[2:]),
        frame_ids=frame_ids,
        sole_corners=sole_corners,
        effort_limit=model.effortLimit[FREE_FLYER_NV:].copy(),
        position_lower=model.lowerPositionLimit[FREE_FLYER_NQ:].copy(),
        position_upper=model.upperPositionLimit[FREE_FLYER_NQ:].copy(),
        velocity_limit=model.velocityLimit[FREE_FLYER_NV:].copy(),
    )


def load_posture(name: str = "standing") -> dict[str, float]:
    """The posture shipped in ``data/postures/<name>.toml``, converted from degrees to radians.

    Args:
        name: the file name without ``.toml``.

    Returns:
        joint name -> angle in radians, for :meth:`Robot.standing_configuration`.
    """
    available = names("postures")
    if name not in available:
        raise VmwbcInputError(
            f"posture name: got {name!r}, expected one of {', '.join(available)} "
            "(the files of data/postures/)"
        )
    degrees = tomllib.loads(data_file("postures", f"{name}.toml").read_text(encoding="utf-8"))
    return {
        joint: float(np.radians(as_finite_array(joint, angle, ndim=0)))
        for joint, angle in degrees.items()
    }


def _add_operational_frame(
    model: pin.Model, name: str, urdf_frame: str, offset: np.ndarray | None
) -> int:
    """Add frame ``name`` at ``offset`` (metres, in ``urdf_frame``'s axes) from ``urdf_frame``."""
    parent_id = model.getFrameId(urdf_frame)
    parent = model.frames[parent_id]
    shift = pin.SE3(np.eye(3), np.zeros(3) if offset is None else offset)
    return model.addFrame(
        pin.Frame(name, parent.parentJoint, parent_id, parent.placement * shift, pin.OP_FRAME)
    )
