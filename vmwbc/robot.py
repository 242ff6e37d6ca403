"""The iCub model: a cleaned URDF, its Pinocchio model and the operational frames of the paper.

The paper controls a simulated iCub with 32 actuated degrees of freedom (§III, footnote 4).
This module loads that robot from the `icub-models` wheel and gives it the frames the tasks of
§III speak of: the centre of the base of each palm (``left_hand``, ``right_hand``), the soles
(``left_sole``, ``right_sole``) and the waist (``waist``).

Three URDF files are written to a cache folder (``~/.cache/vmwbc``, or ``$VMWBC_CACHE_DIR``):

- the *cleaned* URDF, for Pinocchio and viewers: the source without its Gazebo plugins and
  sensor tags, mesh paths made absolute; its 174 links without ``<inertial>`` keep their
  URDF meaning of zero mass;
- the *lumped* URDF, for PyBullet: one link per moving body, written from the Pinocchio model
  (each fixed-joint chain merged into its moving parent, its inertia summed about the merged
  centre of mass, its geometry re-posed), so the simulator and the model agree by construction.
  PyBullet cannot do this merge itself: with ``URDF_MERGE_FIXED_LINKS`` it resets the inertial
  frame of every link it merges into to the link origin (bullet3 pull request #4683), which moves
  the waist's centre of mass by 5 cm; and without merging it gives each massless link 1 kg;
- the lumped URDF with the two sole boxes as its only geometry, for a headless world where only
  the feet touch the ground: PyBullet updates the bounding box of every collision mesh at every
  step, even of links that can touch nothing, and loading the visual meshes takes a quarter of
  a second that no one sees.

Each file name carries a hash of the source URDF and :data:`CLEANER_VERSION`, so the files are
rebuilt only when either changes.
"""

from __future__ import annotations

import copy
import hashlib
import os
import tempfile
import tomllib
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import icub_models
import numpy as np
import pinocchio as pin

from vmwbc.errors import VmwbcInputError, as_finite_array

ROBOT_NAME = "iCubGazeboV2_5"
"""The icub-models robot of the paper: the 32-DoF iCub (legs, torso, arms to the wrist, neck)."""

CLEANER_VERSION = 2
"""Bump when the cleaning or lumping below changes, so that cached URDFs are rebuilt."""

POSTURES_DIR = Path(__file__).resolve().parent.parent / "data" / "postures"
"""Folder of postures: one TOML file each, joint name = angle in degrees."""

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
each hand runs along its frame's x axis, from the wrist (x = 0) through the palm (|x| from 0.01
to 0.08 m) to the finger tips (|x| ≈ 0.15 m): towards +x for the left hand but towards −x for
the right one, the two URDF frames not being mirror images. The hand is thin along y, its palm
face (the thumb's side) at y ≈ −0.017 m, and wide along z (thumb at z ≈ 0.1 m). The authors'
controller put the hand task point 5 cm along the hand frame's x axis (DESIGN.md §3): the
middle of the palm's length, on the wrist axis. The same 5 cm is kept here, towards the fingers
of each hand.
"""


def cache_dir() -> Path:
    """The folder of the cleaned URDFs: ``$VMWBC_CACHE_DIR``, or ``~/.cache/vmwbc``."""
    return Path(os.environ.get("VMWBC_CACHE_DIR", Path.home() / ".cache" / "vmwbc"))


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
        joint_names: the 32 actuated joints in Pinocchio's ``q[7:]`` order.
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
            q[7 + self.joint_names.index(joint)] = float(as_finite_array(joint, angle, ndim=0))
        outside = (q[7:] < self.position_lower) | (q[7:] > self.position_upper)
        if np.any(outside):
            i = int(np.argmax(outside))
            raise VmwbcInputError(
                f"posture: {self.joint_names[i]} at {np.degrees(q[7 + i]):.1f} deg is outside its "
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
    digest = hashlib.sha256(f"{CLEANER_VERSION}\n{source}".encode()).hexdigest()[:16]
    urdf_path = cache_dir() / f"{name}-{digest}.urdf"
    simulation_urdf_path = cache_dir() / f"{name}-{digest}-lumped.urdf"
    soles_urdf_path = cache_dir() / f"{name}-{digest}-lumped-soles.urdf"

    urdf = _cleaned_urdf(ET.fromstring(source), Path(icub_models.get_models_path()).parent.parent)
    if not urdf_path.exists():
        _write_atomically(urdf_path, ET.tostring(urdf, encoding="unicode"))
    model = pin.buildModelFromUrdf(str(urdf_path), pin.JointModelFreeFlyer())
    if not (simulation_urdf_path.exists() and soles_urdf_path.exists()):
        lumped = _lumped_urdf(urdf, model)
        _write_atomically(simulation_urdf_path, ET.tostring(lumped, "unicode"))
        _write_atomically(soles_urdf_path, ET.tostring(_soles_only(lumped), "unicode"))

    missing = [frame for frame in URDF_FRAMES.values() if not model.existFrame(frame)]
    if missing:
        raise VmwbcInputError(
            f"robot name: {name!r} has no frame {missing[0]!r}; vmwbc needs the frames "
            f"{', '.join(URDF_FRAMES.values())}"
        )
    sole_corners = {}
    offsets = dict(PALM_CENTRE_OFFSETS)
    for side in ("left_sole", "right_sole"):
        corners = _contact_face_corners(urdf, model, URDF_FRAMES[side])
        offsets[side] = np.array([0.0, 0.0, corners[0, 2]])
        sole_corners[side] = corners - offsets[side]
    frame_ids = {
        frame: _add_operational_frame(model, frame, URDF_FRAMES[frame], offsets.get(frame))
        for frame in URDF_FRAMES
    }
    return Robot(
        name=name,
        urdf_path=urdf_path,
        simulation_urdf_path=simulation_urdf_path,
        soles_urdf_path=soles_urdf_path,
        model=model,
        data=model.createData(),
        joint_names=tuple(model.names[2:]),
        frame_ids=frame_ids,
        sole_corners=sole_corners,
        effort_limit=model.effortLimit[6:].copy(),
        position_lower=model.lowerPositionLimit[7:].copy(),
        position_upper=model.upperPositionLimit[7:].copy(),
        velocity_limit=model.velocityLimit[6:].copy(),
    )


def load_posture(name: str = "standing") -> dict[str, float]:
    """The posture stored in ``data/postures/<name>.toml``, converted from degrees to radians.

    Args:
        name: the file name without ``.toml``.

    Returns:
        joint name -> angle in radians, for :meth:`Robot.standing_configuration`.
    """
    available = sorted(path.stem for path in POSTURES_DIR.glob("*.toml"))
    if name not in available:
        raise VmwbcInputError(
            f"posture name: got {name!r}, expected one of {', '.join(available)} "
            f"(files in {POSTURES_DIR})"
        )
    with open(POSTURES_DIR / f"{name}.toml", "rb") as file:
        degrees = tomllib.load(file)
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


def _contact_face_corners(urdf: ET.Element, model: pin.Model, sole_frame: str) -> np.ndarray:
    """Corners of the bottom face of the foot's collision box, in the URDF sole frame.

    The foot is the link that carries ``sole_frame``; its collision geometry is a box. Of the
    box's 8 corners, the 4 lowest along the sole frame's z axis are the face that touches the
    ground. On the iCub they lie 10.5 mm below the URDF sole frame (as does the bottom of the
    foot mesh), so the operational sole frame is moved down onto that face: the ground
    contact, the centre of pressure and "soles at z = 0" then all refer to the same plane.

    Returns:
        shape (4, 3), counter-clockwise seen from above.
    """
    foot = next(
        joint.find("parent").get("link")
        for joint in urdf.findall("joint")
        if joint.find("child").get("link") == sole_frame
    )
    collision = urdf.find(f"link[@name='{foot}']/collision")
    size = np.array(collision.find("geometry/box").get("size").split(), dtype=float)
    signs = np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T
    box = _placement(collision.find("origin"))
    sole_from_foot = (
        model.frames[model.getFrameId(sole_frame)].placement.inverse()
        * model.frames[model.getFrameId(foot)].placement
        * box
    )
    corners = (signs * size / 2.0) @ sole_from_foot.rotation.T + sole_from_foot.translation
    bottom = corners[np.argsort(corners[:, 2])[:4]]
    centre = bottom.mean(axis=0)
    return bottom[np.argsort(np.arctan2(bottom[:, 1] - centre[1], bottom[:, 0] - centre[0]))]


def _cleaned_urdf(urdf: ET.Element, mesh_root: Path) -> ET.Element:
    """``urdf`` without ``<gazebo>`` and ``<sensor>`` tags, ``package://`` mesh paths absolute.

    Args:
        urdf: the parsed source URDF (modified in place and returned).
        mesh_root: the folder ``package://`` refers to.
    """
    for tag in ("gazebo", "sensor"):
        for element in urdf.findall(tag):
            urdf.remove(element)
    for mesh in urdf.iter("mesh"):
        path = mesh_root / mesh.get("filename").removeprefix("package://")
        if not path.is_file():
            raise FileNotFoundError(f"mesh {mesh.get('filename')} not found at {path}")
        mesh.set("filename", str(path))
    return urdf


def _lumped_urdf(urdf: ET.Element, model: pin.Model) -> ET.Element:
    """The URDF of ``model``'s moving bodies: fixed joints gone, their links merged.

    Pinocchio already merged every fixed-joint chain into the joint that moves it: its
    ``inertias[j]`` is the spatial inertia of body ``j`` about its centre of mass, in the frame
    of joint ``j`` (which is the URDF frame of the joint's child link), and ``jointPlacements[j]``
    is the pose of joint ``j`` in its parent joint's frame. Each body becomes one link named
    after that child link; the visual and collision elements of every link it absorbed are
    re-posed into it with the BODY frame placements.
    """
    joints = {joint.get("name"): joint for joint in urdf.findall("joint")}
    children = {joint.find("child").get("link") for joint in joints.values()}
    root = next(
        link.get("name") for link in urdf.findall("link") if link.get("name") not in children
    )
    robot = ET.Element("robot", name=urdf.get("name"))
    links = {}
    for joint_id in range(1, model.njoints):
        name = model.names[joint_id]
        link_name = joints[name].find("child").get("link") if name in joints else root
        links[joint_id] = ET.SubElement(robot, "link", name=link_name)
        links[joint_id].append(_inertial_element(model.inertias[joint_id]))
    for link in urdf.findall("link"):
        frame = model.frames[model.getFrameId(link.get("name"), pin.BODY)]
        for geometry in link.findall("visual") + link.findall("collision"):
            moved = copy.deepcopy(geometry)
            placement = frame.placement * _placement(geometry.find("origin"))
            if moved.find("origin") is not None:
                moved.remove(moved.find("origin"))
            moved.insert(0, _origin_element(placement))
            links[frame.parentJoint].append(moved)
    for joint_id in range(2, model.njoints):
        source = joints[model.names[joint_id]]
        joint = ET.SubElement(robot, "joint", name=model.names[joint_id], type=source.get("type"))
        joint.append(_origin_element(model.jointPlacements[joint_id]))
        ET.SubElement(joint, "parent", link=links[model.parents[joint_id]].get("name"))
        ET.SubElement(joint, "child", link=links[joint_id].get("name"))
        joint.append(copy.deepcopy(source.find("axis")))
        joint.append(copy.deepcopy(source.find("limit")))
    return robot


def _soles_only(lumped: ET.Element) -> ET.Element:
    """A copy of the lumped URDF whose only geometry is the soles' collision boxes.

    The iCub's feet carry its only box collisions (:func:`_contact_face_corners` reads them);
    every other collision element is a mesh. The bodies, their inertias and joints are unchanged.
    """
    soles = copy.deepcopy(lumped)
    for link in soles.iter("link"):
        for geometry in link.findall("visual") + link.findall("collision"):
            if geometry.tag == "visual" or geometry.find("geometry/box") is None:
                link.remove(geometry)
    boxes = len(soles.findall("link/collision"))
    if boxes != 2:
        raise VmwbcInputError(f"robot URDF: got {boxes} box collisions, expected the 2 soles")
    return soles


def _inertial_element(inertia: pin.Inertia) -> ET.Element:
    """A URDF ``<inertial>`` for ``inertia``, given in its principal axes.

    ``I_c = R diag(λ) Rᵀ``: the origin is the centre of mass ``c``, its rpy the principal
    axes ``R``, the tensor ``diag(λ)``. PyBullet diagonalises any tensor it reads with an
    iterative method accurate to about 1e-6 rad, which would shift its link frames (they hang
    off the principal axes) by 1e-7 m; an already diagonal tensor it keeps exactly.
    """
    moments, axes = np.linalg.eigh(inertia.inertia)
    axes[:, 2] = np.cross(axes[:, 0], axes[:, 1])  # a rotation: right-handed axes
    element = ET.Element("inertial")
    element.append(_origin_element(pin.SE3(axes, inertia.lever)))
    ET.SubElement(element, "mass", value=_numbers([inertia.mass]))
    ET.SubElement(
        element,
        "inertia",
        ixx=_numbers(moments[:1]),
        ixy="0",
        ixz="0",
        iyy=_numbers(moments[1:2]),
        iyz="0",
        izz=_numbers(moments[2:]),
    )
    return element


def _placement(origin: ET.Element | None) -> pin.SE3:
    """The pose a URDF ``<origin xyz rpy>`` element describes (identity when absent)."""
    if origin is None:
        return pin.SE3.Identity()
    xyz = np.array(origin.get("xyz", "0 0 0").split(), dtype=float)
    rpy = np.array(origin.get("rpy", "0 0 0").split(), dtype=float)
    return pin.SE3(pin.rpy.rpyToMatrix(rpy), xyz)


def _origin_element(placement: pin.SE3) -> ET.Element:
    """A URDF ``<origin>`` element for ``placement`` (URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    return ET.Element("origin", xyz=_numbers(placement.translation), rpy=_numbers(rpy))


def _numbers(values: object) -> str:
    """Floats as URDF text, with every digit kept."""
    return " ".join(repr(float(value)) for value in np.ravel(values))


def _write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file, so no reader sees half a file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.NamedTemporaryFile("w", dir=path.parent, suffix=".tmp", delete=False) as file:
        file.write(text)
    os.chmod(file.name, 0o644)
    os.replace(file.name, path)
