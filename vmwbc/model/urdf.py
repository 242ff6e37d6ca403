"""The iCub's URDF made fit for Pinocchio and PyBullet: cleaned, lumped, and soles only.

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
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from vmwbc.errors import VmwbcInputError

CLEANER_VERSION = 2
"""Bump when the cleaning or lumping below changes, so that cached URDFs are rebuilt."""


def cache_dir() -> Path:
    """The folder of the cleaned URDFs: ``$VMWBC_CACHE_DIR``, or ``~/.cache/vmwbc``."""
    return Path(os.environ.get("VMWBC_CACHE_DIR", Path.home() / ".cache" / "vmwbc"))


@dataclass(frozen=True)
class UrdfFiles:
    """Where the three URDFs of one source are cached (see the module docstring)."""

    cleaned: Path
    lumped: Path
    soles: Path


def cached_files(name: str, source: str) -> UrdfFiles:
    """The cache paths of robot ``name``'s URDFs, named by a hash of ``source`` and
    :data:`CLEANER_VERSION`."""
    digest = hashlib.sha256(f"{CLEANER_VERSION}\n{source}".encode()).hexdigest()[:16]
    stem = cache_dir() / f"{name}-{digest}"
    return UrdfFiles(cleaned=stem.with_name(f"{stem.name}.urdf"),
                     lumped=stem.with_name(f"{stem.name}-lumped.urdf"),
                     soles=stem.with_name(f"{stem.name}-lumped-soles.urdf"))


def contact_face_corners(urdf: ET.Element, model: pin.Model, sole_frame: str) -> np.ndarray:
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


def cleaned_urdf(urdf: ET.Element, mesh_root: Path) -> ET.Element:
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


def lumped_urdf(urdf: ET.Element, model: pin.Model) -> ET.Element:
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


def soles_only(lumped: ET.Element) -> ET.Element:
    """A copy of the lumped URDF whose only geometry is the soles' collision boxes.

    The iCub's feet carry its only box collisions (:func:`contact_face_corners` reads them);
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
