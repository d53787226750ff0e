"""Kinematic + collision model of a Panda for planning (pinocchio, coal), in the world frame.

The model mirrors ManiSkill's table scene (TableSceneBuilder, which the project's tasks share): the
robot base at a position the task states (no rotation), ManiSkill's table as a box whose top is
z = 0, and the floor.
Joints that a plan does not move (the gripper's fingers) are locked at a given opening, so a
configuration is the arm's 7 joints. Boxes can be added for the objects of a task (:meth:`RobotModel.add_box`):
fixed in the world (an obstacle) or held at the TCP (an object in the gripper), each switched on and
off per planning phase. Self-collision pairs come
from the URDF minus the SRDF's disabled pairs; every moving link is checked against table and floor
(link0 is bolted to the table, pinocchio skips it as it hangs on the universe joint). Meshes are
replaced by their convex hulls, as PhysX does for the simulated links.
"""
from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

import coal
import pinocchio as pin

# The table's collision box as TableSceneBuilder builds it (box of half sizes (1.209, 0.6045, 0.46)
# centred 0.46 above the actor origin, actor at (-0.12, 0, -0.9196) turned 90 deg about z), so in
# the world: x in [-0.7245, 0.4845], y in [-1.209, 1.209], z in [-0.9196, 0].
TABLE_CENTER = np.array([-0.12, 0.0, -0.9196429 / 2])
TABLE_HALF = np.array([1.209 / 2, 2.418 / 2, 0.9196429 / 2])
FLOOR_Z = -0.9196429


def panda_asset_dir() -> Path:
    from mani_skill import PACKAGE_ASSET_DIR

    return Path(PACKAGE_ASSET_DIR) / "robots" / "panda"


@dataclass
class RobotModel:
    """Pinocchio model of one arm with its collision world; all positions in the world frame."""

    model: pin.Model
    geom: pin.GeometryModel
    tcp_frame: int
    base_pos: np.ndarray
    data: pin.Data = field(init=False, repr=False)
    gdata: pin.GeometryData = field(init=False, repr=False)

    _boxes: dict[str, tuple[int, list[int]]] = field(init=False, repr=False, default_factory=dict)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self.gdata = pin.GeometryData(self.geom)

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def q_lower(self) -> np.ndarray:
        return self.model.lowerPositionLimit.copy()

    @property
    def q_upper(self) -> np.ndarray:
        return self.model.upperPositionLimit.copy()

    @property
    def v_max(self) -> np.ndarray:
        return self.model.velocityLimit.copy()

    def tcp_position(self, q: np.ndarray) -> np.ndarray:
        """World position of the TCP at joint configuration q."""
        pin.forwardKinematics(self.model, self.data, q)
        return pin.updateFramePlacement(self.model, self.data, self.tcp_frame).translation + self.base_pos

    def tcp_pose(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """World (position, rotation matrix) of the TCP at q."""
        pin.forwardKinematics(self.model, self.data, q)
        oMf = pin.updateFramePlacement(self.model, self.data, self.tcp_frame)
        return oMf.translation + self.base_pos, oMf.rotation.copy()

    def tcp_pose_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(world TCP position, rotation, 6 x nq Jacobian [linear; angular] in world axes) at q."""
        J = pin.computeFrameJacobian(self.model, self.data, q, self.tcp_frame, pin.LOCAL_WORLD_ALIGNED)
        oMf = self.data.oMf[self.tcp_frame]
        return oMf.translation + self.base_pos, oMf.rotation.copy(), J

    def tcp_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(world TCP position, 3 x nq positional Jacobian) at q, from one kinematics pass."""
        J = pin.computeFrameJacobian(self.model, self.data, q, self.tcp_frame, pin.LOCAL_WORLD_ALIGNED)
        pos = self.data.oMf[self.tcp_frame].translation + self.base_pos
        return pos, J[:3]

    def in_collision(self, q: np.ndarray) -> bool:
        """True if q is outside the joint limits or any checked pair collides."""
        if np.any(q < self.model.lowerPositionLimit) or np.any(q > self.model.upperPositionLimit):
            return True
        return bool(pin.computeCollisions(self.model, self.data, self.geom, self.gdata, q, True))

    def colliding_pairs(self, q: np.ndarray) -> list[tuple[str, str]]:
        """Names of the colliding geometry pairs at q (for diagnostics and tests)."""
        pin.computeCollisions(self.model, self.data, self.geom, self.gdata, q, False)
        names = [g.name for g in self.geom.geometryObjects]
        return [(names[p.first], names[p.second]) for k, p in enumerate(self.geom.collisionPairs)
                if self.gdata.activeCollisionPairs[k] and self.gdata.collisionResults[k].isCollision()]

    def add_box(self, name: str, half_size: np.ndarray, *, at_tcp: bool = False,
                offset: np.ndarray | None = None) -> None:
        """A box checked against the robot (fixed in the world; placed by :meth:`place`), or with
        ``at_tcp`` one held at the TCP (its centre ``offset`` from it, in the TCP's frame), checked
        against the table and the floor.
        Every box is switched off after this (:meth:`enable`): boxes are added before planning."""
        if name in self._boxes:
            raise ValueError(f"the robot model already has a box {name!r}")
        shape = coal.Box(*(2 * np.asarray(half_size, float)))
        if at_tcp:
            frame = self.model.frames[self.tcp_frame]
            at = frame.placement * pin.SE3(np.eye(3), np.zeros(3) if offset is None else np.asarray(offset, float))
            obj = pin.GeometryObject(name, frame.parentJoint, frame.parentFrame, at, shape)
            others = [i for i, g in enumerate(self.geom.geometryObjects) if g.name in ("table", "floor")]
        else:
            obj = pin.GeometryObject(name, 0, 0, pin.SE3.Identity(), shape)
            others = [i for i, g in enumerate(self.geom.geometryObjects) if g.parentJoint != 0]
        oid = self.geom.addGeometryObject(obj)
        for i in others:
            self.geom.addCollisionPair(pin.CollisionPair(i, oid))
        pairs = [k for k, p in enumerate(self.geom.collisionPairs) if oid in (p.first, p.second)]
        self.gdata = pin.GeometryData(self.geom)
        self._boxes[name] = (oid, pairs)
        for other in self._boxes:  # a new GeometryData starts with every pair active
            self.enable(other, False)

    def resize(self, name: str, half_size: np.ndarray, *, offset: np.ndarray | None = None) -> None:
        """Give box ``name`` new half sizes (an object whose size is drawn per episode), and a held
        box a new ``offset`` from the TCP; each box keeps whether it is switched on."""
        oid, _ = self._boxes[name]
        obj = self.geom.geometryObjects[oid]
        obj.geometry = coal.Box(*(2 * np.asarray(half_size, float)))
        if offset is not None:
            if obj.parentJoint == 0:
                raise ValueError(f"box {name!r} is fixed in the world: place it instead")
            frame = self.model.frames[self.tcp_frame]
            obj.placement = frame.placement * pin.SE3(np.eye(3), np.asarray(offset, float))
        active = list(self.gdata.activeCollisionPairs)
        self.gdata = pin.GeometryData(self.geom)  # its collision functors hold the old shapes
        for k, on in enumerate(active):
            if not on:
                self.gdata.deactivateCollisionPair(k)

    def place(self, name: str, position: np.ndarray, rotation: np.ndarray | None = None) -> None:
        """Put the world box ``name`` at a world pose."""
        oid, _ = self._boxes[name]
        rot = np.eye(3) if rotation is None else np.asarray(rotation, float)
        self.geom.geometryObjects[oid].placement = pin.SE3(rot, np.asarray(position, float) - self.base_pos)

    def enable(self, name: str, on: bool = True) -> None:
        """Switch the collision checks of box ``name`` on or off."""
        for k in self._boxes[name][1]:
            if on:
                self.gdata.activateCollisionPair(k)
            else:
                self.gdata.deactivateCollisionPair(k)


def load_robot_model(robot: str = "panda_stick", *, base_pos: Sequence[float], table_padding: float = 0.01,
                     urdf_name: str | None = None, locked: dict[str, float] | None = None) -> RobotModel:
    """Load the URDF/SRDF shipped in the mani-skill package, add table and floor obstacles.

    ``base_pos``: the robot base's world position in the task's scene (the base is not rotated);
    every position the model takes or returns is in that world frame.
    ``table_padding`` raises the table's top (m) so plans keep a margin the PD tracking may eat.
    ``urdf_name``: the asset's file stem when it differs from the robot's name (ManiSkill's
    ``panda`` is ``panda_v2``). ``locked``: joint name -> position for joints that stay fixed.
    """
    base = np.asarray(base_pos, dtype=float)
    if base.shape != (3,):
        raise ValueError(f"base_pos must be a world position (x, y, z), got {base_pos!r}")
    asset_dir = panda_asset_dir()
    stem = urdf_name or robot
    urdf, srdf = asset_dir / f"{stem}.urdf", asset_dir / f"{stem}.srdf"
    if not urdf.is_file():
        raise FileNotFoundError(f"no URDF for robot {robot!r} at {urdf}")
    model = pin.buildModelFromUrdf(str(urdf))
    geom = pin.buildGeomFromUrdf(model, str(urdf), pin.GeometryType.COLLISION, package_dirs=[str(asset_dir)])
    if locked:
        unknown = sorted(set(locked) - set(model.names))
        if unknown:
            raise ValueError(f"robot {robot!r} has no joints {unknown} to lock")
        q_ref = pin.neutral(model)
        for name, value in locked.items():
            q_ref[model.joints[model.getJointId(name)].idx_q] = value
        model, geom = pin.buildReducedModel(model, geom, [model.getJointId(n) for n in locked], q_ref)
    # PhysX collides convex hulls of these meshes; GJK on hulls is also ~7x faster than BVH pairs.
    for g in geom.geometryObjects:
        if isinstance(g.geometry, coal.BVHModelBase):
            g.geometry.buildConvexRepresentation(False)
            g.geometry = g.geometry.convex
    geom.addAllCollisionPairs()
    if srdf.is_file():
        pin.removeCollisionPairs(model, geom, str(srdf))

    robot_geoms = [i for i, g in enumerate(geom.geometryObjects) if g.parentJoint != 0]
    # Obstacles hang on the universe joint, expressed in the robot base frame (= world - base).
    half = TABLE_HALF + np.array([0.0, 0.0, table_padding / 2])
    center = TABLE_CENTER + np.array([0.0, 0.0, table_padding / 2])
    obstacles = [
        ("table", coal.Box(*(2 * half)), center),
        ("floor", coal.Box(20.0, 20.0, 0.02), np.array([0.0, 0.0, FLOOR_Z - 0.01])),
    ]
    for name, shape, pos in obstacles:
        oid = geom.addGeometryObject(pin.GeometryObject(name, 0, 0, pin.SE3(np.eye(3), pos - base), shape))
        for i in robot_geoms:
            geom.addCollisionPair(pin.CollisionPair(i, oid))
    tcp = model.getFrameId("panda_hand_tcp")
    if tcp >= model.nframes:
        raise ValueError(f"robot {robot!r} has no frame 'panda_hand_tcp'")
    return RobotModel(model=model, geom=geom, tcp_frame=tcp, base_pos=base)
