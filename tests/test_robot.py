"""Tests of vmwbc.model.robot: the cleaned URDFs, the Pinocchio model and the operational frames."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import icub_models
import numpy as np
import pinocchio as pin
import pytest

from vmwbc.errors import VmwbcInputError
from vmwbc.model import urdf
from vmwbc.model.robot import ROBOT_NAME, Robot, load_posture, load_robot


@pytest.fixture(scope="module")
def cache(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A private cache folder, so the tests neither read nor write ~/.cache/vmwbc."""
    folder = tmp_path_factory.mktemp("vmwbc-cache")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("VMWBC_CACHE_DIR", str(folder))
        yield folder


@pytest.fixture(scope="module")
def robot(cache: Path) -> Robot:
    return load_robot()


@pytest.fixture(scope="module")
def standing(robot: Robot) -> np.ndarray:
    return robot.standing_configuration(load_posture("standing"))


def source_urdf() -> ET.Element:
    return ET.parse(icub_models.get_model_file(ROBOT_NAME)).getroot()


def test_model_has_the_papers_32_actuated_joints(robot: Robot) -> None:
    assert (robot.nq, robot.nv, robot.na) == (39, 38, 32)
    revolute = [
        joint.get("name")
        for joint in source_urdf().findall("joint")
        if joint.get("type") == "revolute"
    ]
    assert sorted(robot.joint_names) == sorted(revolute)
    for limits in (
        robot.effort_limit,
        robot.position_lower,
        robot.position_upper,
        robot.velocity_limit,
    ):
        assert limits.shape == (32,) and np.all(np.isfinite(limits))
    assert np.all(robot.position_lower < robot.position_upper)


def test_total_mass_is_the_sum_of_the_urdf_link_masses(robot: Robot) -> None:
    masses = [float(mass.get("value")) for mass in source_urdf().iter("mass")]
    assert robot.total_mass == pytest.approx(sum(masses), rel=1e-12)
    assert robot.total_mass == pytest.approx(33.06, abs=0.005)


def test_cleaned_urdf_has_no_simulator_tags_and_absolute_meshes(robot: Robot) -> None:
    cleaned = ET.parse(robot.urdf_path).getroot()
    assert cleaned.find("gazebo") is None and cleaned.find("sensor") is None
    meshes = [Path(mesh.get("filename")) for mesh in cleaned.iter("mesh")]
    assert meshes and all(mesh.is_absolute() and mesh.is_file() for mesh in meshes)


def test_lumped_urdf_has_one_link_per_moving_body(robot: Robot) -> None:
    lumped = ET.parse(robot.simulation_urdf_path).getroot()
    assert len(lumped.findall("link")) == 33
    assert sorted(joint.get("name") for joint in lumped.findall("joint")) == sorted(
        robot.joint_names
    )
    masses = [float(mass.get("value")) for mass in lumped.iter("mass")]
    assert sum(masses) == pytest.approx(robot.total_mass, rel=1e-12)
    assert min(masses) > 0.0


def test_soles_urdf_is_the_lumped_one_with_the_sole_boxes_as_its_only_geometry(
    robot: Robot,
) -> None:
    lumped = ET.parse(robot.simulation_urdf_path).getroot()
    soles = ET.parse(robot.soles_urdf_path).getroot()
    collisions = soles.findall("link/collision")
    assert len(collisions) == 2 and all(c.find("geometry/box") is not None for c in collisions)
    assert len(lumped.findall("link/collision")) > len(collisions)
    assert not soles.findall("link/visual") and lumped.findall("link/visual")
    for tag in ("link/inertial", "joint"):  # the bodies themselves are the same
        assert [ET.tostring(e) for e in soles.findall(tag)] == [
            ET.tostring(e) for e in lumped.findall(tag)]


def test_cached_urdfs_are_reused_and_named_by_source_hash(
    robot: Robot, cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    written = robot.urdf_path.stat().st_mtime_ns
    again = load_robot()
    assert again.urdf_path == robot.urdf_path
    assert again.urdf_path.stat().st_mtime_ns == written
    assert not list(cache.glob("*.partial-*"))
    monkeypatch.setattr(urdf, "CLEANER_VERSION", urdf.CLEANER_VERSION + 1)
    assert load_robot().urdf_path != robot.urdf_path


def test_hand_task_points_are_mirror_images_in_a_symmetric_posture(
    robot: Robot, standing: np.ndarray
) -> None:
    """The palm centres are 5 cm towards the fingers: +x in l_hand but −x in r_hand.

    The standing posture is left/right symmetric and the robot faces +x with y to its left,
    so the two hand task points must be mirror images through the plane y = 0.
    """
    left = robot.frame_position(standing, "left_hand")
    right = robot.frame_position(standing, "right_hand")
    assert left == pytest.approx(right * [1.0, -1.0, 1.0], abs=1e-3)
    assert left[1] > 0.1


def test_sole_corners_are_the_foot_collision_box_bottom(robot: Robot) -> None:
    """The iCub's foot box is 16 cm × 7.2 cm, 5.35 cm behind and 10.65 cm ahead of the ankle."""
    expected_y = {"left_sole": (-0.031, 0.041), "right_sole": (-0.041, 0.031)}
    for sole, corners in robot.sole_corners.items():
        assert corners.shape == (4, 3)
        assert corners[:, 2] == pytest.approx(0.0, abs=1e-12)
        assert sorted(set(corners[:, 0].round(6))) == [-0.0535, 0.1065]
        assert sorted(set(corners[:, 1].round(6))) == list(expected_y[sole])
        edges = np.roll(corners[:, :2], -1, axis=0) - corners[:, :2]
        following = np.roll(edges, -1, axis=0)
        turns = edges[:, 0] * following[:, 1] - edges[:, 1] * following[:, 0]
        assert np.all(turns > 0), "corners must run counter-clockwise"


def test_standing_configuration_puts_both_soles_flat_on_the_ground(
    robot: Robot, standing: np.ndarray
) -> None:
    soles = [robot.frame_placement(standing, sole) for sole in ("left_sole", "right_sole")]
    for sole, corners in zip(soles, robot.sole_corners.values(), strict=True):
        assert np.degrees(np.arccos(sole.rotation[2, 2])) < 0.1
        in_world = corners @ sole.rotation.T + sole.translation
        assert in_world[:, 2] == pytest.approx(0.0, abs=1e-4)
    midpoint = (soles[0].translation + soles[1].translation) / 2.0
    assert midpoint == pytest.approx(np.zeros(3), abs=1e-9)
    assert soles[0].translation[1] > 0.0, "the left foot is on the +y side"
    centre_of_mass = robot.center_of_mass(standing)
    assert -0.0535 < centre_of_mass[0] < 0.1065 and abs(centre_of_mass[1]) < 0.01


def test_operational_frames_are_offsets_of_their_urdf_frames(
    robot: Robot, standing: np.ndarray
) -> None:
    pin.framesForwardKinematics(robot.model, robot.data, standing)
    waist = robot.data.oMf[robot.model.getFrameId("root_link")]
    assert robot.frame_placement(standing, "waist").isApprox(waist)
    hand = robot.data.oMf[robot.model.getFrameId("l_hand")]
    assert hand.actInv(robot.frame_position(standing, "left_hand")) == pytest.approx(
        [0.05, 0.0, 0.0], abs=1e-12
    )
    sole = robot.data.oMf[robot.model.getFrameId("l_sole")]
    assert sole.actInv(robot.frame_position(standing, "left_sole")) == pytest.approx(
        [0.0, 0.0, -0.0105], abs=1e-9
    )


def test_unknown_robot_name_lists_the_icub_models() -> None:
    with pytest.raises(VmwbcInputError, match=r"'iCubV9'.*iCubGazeboV2_5") as error:
        load_robot("iCubV9")
    assert "\n" not in str(error.value)


def test_posture_naming_a_missing_joint_lists_the_joints(robot: Robot) -> None:
    with pytest.raises(VmwbcInputError, match=r"'l_wrist_roll'.*l_hip_pitch.*r_wrist_yaw") as error:
        robot.standing_configuration({"l_wrist_roll": 0.1})
    assert "\n" not in str(error.value)


def test_posture_outside_joint_limits_names_the_limits(robot: Robot) -> None:
    with pytest.raises(VmwbcInputError, match=r"l_knee at 30\.0 deg.*\[-124\.0, 4\.0\]"):
        robot.standing_configuration({**load_posture(), "l_knee": np.radians(30.0)})


def test_unknown_posture_file_and_frame_list_what_exists(robot: Robot) -> None:
    with pytest.raises(VmwbcInputError, match=r"'kneeling'.*standing"):
        load_posture("kneeling")
    with pytest.raises(VmwbcInputError, match=r"'l_palm'.*left_hand.*waist"):
        robot.frame_position(pin.neutral(robot.model), "l_palm")


def test_configuration_of_the_wrong_size_is_refused(robot: Robot) -> None:
    with pytest.raises(VmwbcInputError, match=r"q: got an array of shape \(38,\).*\(39,\)"):
        robot.center_of_mass(np.zeros(38))
