"""The benchmark's peers on scpcore's protocol: the same robot URDF and scene, 1/240 s steps, 24 steps per
action, 10 actions per branch, 128x128 camera images from the robot's `eyes` link.

pybullet: saveState/restoreState, stepSimulation, getCameraImage with its CPU TinyRenderer (no shadows).
MuJoCo: mj_getState/mj_setState (mjSTATE_INTEGRATION, the bit-exact set), mj_step, its off-screen renderer
(no shadows, to match scpcore's shading).
Both get the start states sampled by scpcore (base pose, joint positions, object poses), so every system runs
the same experiments from the same situations.

Each peer is set up as its experienced users would for this work (docs/benchmarks.md):
- the robot link pairs scpcore never collides (Model.never_colliding_link_pairs: touching in the zero pose, or
  on the two sides of one moving joint) are excluded from collision;
- motors hold a zero target: pybullet's velocity motor with the URDF effort; MuJoCo velocity servos with
  kv = 1e6, force-limited to the URDF effort (a velocity servo is a damper: at kv 200 the held torso sinks by
  20-30 cm in 1 s, at kv 2e4 still by 14 mm; MuJoCo's implicitfast integrator keeps a large kv stable);
- sleeping where the simulator has it: movable objects start asleep, as scpcore's settled starts leave them,
  and every restore puts them back to sleep, so both branches begin alike.
`sanity()` measures every system the same way before any ratio is reported.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scpcore

# MuJoCo's renderer needs its GL platform chosen before mujoco is imported: headless EGL, as scpcore's default.
os.environ.setdefault("MUJOCO_GL", "egl")

DT = 1.0 / 240.0
MUJOCO_KV = 1e6  # a velocity servo stiff enough to hold: the torso sinks 0.6 mm in 1 s (14 mm at kv 2e4)
STEPS_PER_ACTION = 24
SIZE = 128
FOV_Y = 90.0


@dataclass
class StartPose:
    base: np.ndarray     # x y z qx qy qz qw
    joints: np.ndarray   # per DOF
    objects: np.ndarray  # (objects, 7), element frames


def start_poses(model: scpcore.Model, states: np.ndarray) -> list[StartPose]:
    world = scpcore.World(model)
    poses = []
    for state in states:
        world.set_state(state.tobytes())
        poses.append(StartPose(world.body_pose(1), world.joint_positions(), world.object_poses()))
    return poses


def _quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    x, y, z, w = q
    u = np.array([x, y, z])
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def _rpy_to_quat(roll: float, pitch: float, yaw: float) -> list[float]:
    cr, sr, cp, sp, cy, sy = (math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2),
                              math.cos(yaw / 2), math.sin(yaw / 2))
    return [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy]


def _scene(scene_path: Path) -> list[dict[str, Any]]:
    return json.loads(scene_path.read_text())["elements"]


def never_colliding_link_pairs(model: scpcore.Model) -> list[tuple[str, str]]:
    """Link name pairs scpcore never lets collide (Model.never_colliding_link_pairs)."""
    return [(model.body_names[a], model.body_names[b]) for a, b in model.never_colliding_link_pairs]


class StageSeconds:
    """Seconds a peer spent restoring, stepping and rendering, summed over its branches."""

    def __init__(self) -> None:
        self.restore = self.physics = self.render = 0.0

    def add(self, started: float, restored: float, simulated: float, rendered: float) -> None:
        self.restore += restored - started
        self.physics += simulated - restored
        self.render += rendered - simulated


class PybulletPeer:
    name = "pybullet"

    def __init__(self, model: scpcore.Model) -> None:
        import pybullet as p

        self.stage_s = StageSeconds()
        self.p = p
        self.client = p.connect(p.DIRECT)
        c = self.client
        p.setTimeStep(DT, physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setPhysicsEngineParameter(numSolverIterations=50, physicsClientId=c)
        self.robot = p.loadURDF(str(model.robot_path), useFixedBase=False,
                                flags=p.URDF_USE_SELF_COLLISION | p.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT,
                                physicsClientId=c)
        names = {p.getJointInfo(self.robot, j, physicsClientId=c)[1].decode(): j
                 for j in range(p.getNumJoints(self.robot, physicsClientId=c))}
        self.joints = [names[d] for d in model.dof_names]
        self.eyes = next(j for j in range(p.getNumJoints(self.robot, physicsClientId=c))
                         if p.getJointInfo(self.robot, j, physicsClientId=c)[12].decode() == "eyes")
        self.velocities = np.array([d.max_velocity for d in model.dofs])
        self.efforts = [d.max_effort for d in model.dofs]
        # pybullet's default motors would hold every joint: switch them off, as its own examples do.
        p.setJointMotorControlArray(self.robot, list(range(p.getNumJoints(self.robot, physicsClientId=c))),
                                    p.VELOCITY_CONTROL, forces=[0.0] * p.getNumJoints(self.robot, physicsClientId=c),
                                    physicsClientId=c)
        links = {p.getJointInfo(self.robot, j, physicsClientId=c)[12].decode(): j
                 for j in range(p.getNumJoints(self.robot, physicsClientId=c))}
        links[p.getBodyInfo(self.robot, physicsClientId=c)[0].decode()] = -1
        for a, b in never_colliding_link_pairs(model):
            p.setCollisionFilterPair(self.robot, self.robot, links[a], links[b], 0, physicsClientId=c)
        self.torso = links.get("torso_lift_link")
        self.objects: list[int] = []
        for element in _scene(model.scene_path):
            body = self._element(element)
            if element["category"] == "object":
                self.objects.append(body)
                p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING, physicsClientId=c)
        self.projection = p.computeProjectionMatrixFOV(FOV_Y, 1.0, 0.02, 50.0, physicsClientId=c)
        self.saved: list[int] = []

    def _element(self, element: dict[str, Any]) -> int:
        """One scene element as a pybullet body with compound collision and visual shapes."""
        p, c = self.p, self.client
        types, half_extents, radii, lengths, positions, orientations, colours = [], [], [], [], [], [], []
        for part in element["parts"]:
            shape = part["shape"]
            types.append({"box": p.GEOM_BOX, "cylinder": p.GEOM_CYLINDER, "sphere": p.GEOM_SPHERE}[shape])
            half_extents.append([s / 2 for s in part["size"]] if shape == "box" else [0, 0, 0])
            radii.append(part.get("radius", 0.0))
            lengths.append(part.get("length", 0.0))
            positions.append(part.get("offset", [0, 0, 0]))
            orientations.append(_rpy_to_quat(*np.radians(part.get("rpy_deg", [0, 0, 0]))))
            colours.append(part.get("colour", element.get("colour", [0.7, 0.7, 0.7])) + [1.0])
        collision = p.createCollisionShapeArray(types, halfExtents=half_extents, radii=radii, lengths=lengths,
                                                collisionFramePositions=positions,
                                                collisionFrameOrientations=orientations, physicsClientId=c)
        visual = p.createVisualShapeArray(types, halfExtents=half_extents, radii=radii, lengths=lengths,
                                          rgbaColors=colours, visualFramePositions=positions,
                                          visualFrameOrientations=orientations, physicsClientId=c)
        mass = element.get("mass", 0.0) if element["category"] == "object" else 0.0
        yaw = math.radians(element.get("yaw_deg", 0.0))
        body = p.createMultiBody(baseMass=mass, baseCollisionShapeIndex=collision, baseVisualShapeIndex=visual,
                                 basePosition=element["pos"], baseOrientation=_rpy_to_quat(0, 0, yaw),
                                 physicsClientId=c)
        p.changeDynamics(body, -1, lateralFriction=element.get("friction", 0.8), physicsClientId=c)
        return body

    def prepare(self, starts: list[StartPose]) -> None:
        p, c = self.p, self.client
        self.saved = []
        # pybullet places a base by its inertial frame; scpcore reports the URDF link frame.
        inertial_position, inertial_orientation = p.getDynamicsInfo(self.robot, -1, physicsClientId=c)[3:5]
        for start in starts:
            position, orientation = p.multiplyTransforms(start.base[:3], start.base[3:], inertial_position,
                                                         inertial_orientation, physicsClientId=c)
            p.resetBasePositionAndOrientation(self.robot, position, orientation, physicsClientId=c)
            p.resetBaseVelocity(self.robot, [0, 0, 0], [0, 0, 0], physicsClientId=c)
            for joint, q in zip(self.joints, start.joints):
                p.resetJointState(self.robot, joint, q, 0.0, physicsClientId=c)
            for body, pose in zip(self.objects, start.objects):
                p.resetBasePositionAndOrientation(body, pose[:3], pose[3:], physicsClientId=c)
                p.resetBaseVelocity(body, [0, 0, 0], [0, 0, 0], physicsClientId=c)
            self.saved.append(p.saveState(physicsClientId=c))

    def restore(self, start: int) -> None:
        p, c = self.p, self.client
        p.restoreState(self.saved[start], physicsClientId=c)
        for body in self.objects:  # a restored world is awake; a settled start's objects sleep
            p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_SLEEP, physicsClientId=c)

    def hold(self, steps: int) -> None:
        p, c = self.p, self.client
        p.setJointMotorControlArray(self.robot, self.joints, p.VELOCITY_CONTROL, targetVelocities=[0.0] * len(self.joints),
                                    forces=self.efforts, physicsClientId=c)
        for _ in range(steps):
            p.stepSimulation(physicsClientId=c)

    def probe(self) -> dict[str, Any]:
        """Base link frame position, torso lift link height, object positions (for the sanity check)."""
        p, c = self.p, self.client
        inertial_position, inertial_orientation = p.getDynamicsInfo(self.robot, -1, physicsClientId=c)[3:5]
        com, orientation = p.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        inverse = p.invertTransform(inertial_position, inertial_orientation)
        base = np.array(p.multiplyTransforms(com, orientation, *inverse)[0])
        torso = p.getLinkState(self.robot, self.torso, computeForwardKinematics=True, physicsClientId=c)[4][2]
        objects = np.array([p.getBasePositionAndOrientation(b, physicsClientId=c)[0] for b in self.objects])
        return {"base": base, "torso_z": float(torso), "objects": objects}

    def branch(self, start: int, dof: int, values: np.ndarray) -> np.ndarray:
        p, c = self.p, self.client
        started = time.perf_counter()
        self.restore(start)
        restored = time.perf_counter()
        targets = np.zeros(len(self.joints))
        for value in values:
            targets[:] = 0.0
            targets[dof] = value * self.velocities[dof]
            p.setJointMotorControlArray(self.robot, self.joints, p.VELOCITY_CONTROL, targetVelocities=targets.tolist(),
                                        forces=self.efforts, physicsClientId=c)
            for _ in range(STEPS_PER_ACTION):
                p.stepSimulation(physicsClientId=c)
        simulated = time.perf_counter()
        image = self.render() if self.rendering else np.empty(0)
        self.stage_s.add(started, restored, simulated, time.perf_counter())
        return image

    rendering = True

    def render(self) -> np.ndarray:
        p, c = self.p, self.client
        state = p.getLinkState(self.robot, self.eyes, computeForwardKinematics=True, physicsClientId=c)
        eye, orientation = np.array(state[4]), np.array(state[5])
        forward = _quat_rotate(orientation, np.array([1.0, 0.0, 0.0]))
        view = p.computeViewMatrix(eye.tolist(), (eye + forward).tolist(), [0, 0, 1], physicsClientId=c)
        _, _, rgba, _, _ = p.getCameraImage(SIZE, SIZE, view, self.projection, renderer=p.ER_TINY_RENDERER,
                                            physicsClientId=c)
        return np.asarray(rgba, dtype=np.uint8).reshape(SIZE, SIZE, 4)[..., :3]

    def close(self) -> None:
        self.p.disconnect(physicsClientId=self.client)


class MujocoPeer:
    name = "mujoco"

    def __init__(self, model: scpcore.Model, dt: float = DT) -> None:
        import mujoco

        self.stage_s = StageSeconds()
        self.mj = mujoco
        self.dt = dt
        self.steps_per_action = int(round(STEPS_PER_ACTION * DT / dt))  # 0.1 s actions at any step
        spec = self._spec(model)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, SIZE, SIZE)
        self.renderer.disable_segmentation_rendering()
        self.scene_option = mujoco.MjvOption()
        self.actuators = [mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"motor_{d}")
                          for d in model.dof_names]
        self.qpos_address = [self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT, d)]
                             for d in model.dof_names]
        self.velocities = np.array([d.max_velocity for d in model.dofs])
        self.object_joints = [self.model.jnt_qposadr[mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_JOINT,
                                                                        f"{n}_free")] for n in model.object_names]
        self.object_names = list(model.object_names)
        self.state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self.saved: list[np.ndarray] = []

    def _spec(self, model: scpcore.Model) -> Any:
        mujoco = self.mj
        # The URDF as MuJoCo imports it, keeping fixed links (the camera link) as bodies.
        text = model.robot_path.read_text().replace(
            '<robot name="fetch">',
            '<robot name="fetch"><mujoco><compiler fusestatic="false" discardvisual="false" '
            'balanceinertia="true"/></mujoco>', 1)
        spec = mujoco.MjSpec.from_string(text)
        spec.option.timestep = self.dt
        spec.option.gravity = [0, 0, -9.81]
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        spec.visual.quality.shadowsize = 0
        base = spec.body("base_link")
        base.add_freejoint(name="base_free")
        for dof in model.dofs:
            actuator = spec.add_actuator(name=f"motor_{dof.name}", target=dof.name,
                                         trntype=mujoco.mjtTrn.mjTRN_JOINT)
            actuator.set_to_velocity(kv=MUJOCO_KV)
            actuator.forcelimited = True
            actuator.forcerange = [-dof.max_effort, dof.max_effort]
        for a, b in never_colliding_link_pairs(model):
            spec.add_exclude(bodyname1=a, bodyname2=b)
        spec.option.enableflags |= mujoco.mjtEnableBit.mjENBL_SLEEP
        eyes = spec.body("eyes")
        # MuJoCo cameras look along -z with +y up; the eyes frame looks along +x with +z up.
        eyes.add_camera(name="eyes_camera", fovy=FOV_Y, quat=[0.5, 0.5, -0.5, -0.5])
        world = spec.worldbody
        for element in _scene(model.scene_path):
            yaw = math.radians(element.get("yaw_deg", 0.0))
            quat = [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]
            if element["category"] == "object":
                body = world.add_body(name=element["name"], pos=element["pos"], quat=quat)
                body.add_freejoint(name=f"{element['name']}_free")
                body.sleep = mujoco.mjtSleepPolicy.mjSLEEP_INIT  # settled objects start asleep
                parent = body
            else:
                parent = world.add_body(name=element["name"], pos=element["pos"], quat=quat)
            volumes = [self._volume(part) for part in element["parts"]]
            for part, volume in zip(element["parts"], volumes):
                rpy = np.radians(part.get("rpy_deg", [0, 0, 0]))
                x, y, z, w = _rpy_to_quat(*rpy)
                colour = part.get("colour", element.get("colour", [0.7, 0.7, 0.7])) + [1.0]
                geom = parent.add_geom(pos=part.get("offset", [0, 0, 0]), quat=[w, x, y, z], rgba=colour,
                                       friction=[element.get("friction", 0.8), 0.005, 0.0001])
                if part["shape"] == "box":
                    geom.type = mujoco.mjtGeom.mjGEOM_BOX
                    geom.size = [s / 2 for s in part["size"]]
                elif part["shape"] == "cylinder":
                    geom.type = mujoco.mjtGeom.mjGEOM_CYLINDER
                    geom.size = [part["radius"], part["length"] / 2, 0]
                else:
                    geom.type = mujoco.mjtGeom.mjGEOM_SPHERE
                    geom.size = [part["radius"], 0, 0]
                if element["category"] == "object":
                    geom.mass = element["mass"] * volume / sum(volumes)
        return spec

    @staticmethod
    def _volume(part: dict[str, Any]) -> float:
        if part["shape"] == "box":
            return float(np.prod(part["size"]))
        if part["shape"] == "cylinder":
            return math.pi * part["radius"] ** 2 * part["length"]
        return 4.0 / 3.0 * math.pi * part["radius"] ** 3

    def prepare(self, starts: list[StartPose]) -> None:
        mj, m, d = self.mj, self.model, self.data
        base = m.jnt_qposadr[mj.mj_name2id(m, mj.mjtObj.mjOBJ_JOINT, "base_free")]
        self.saved = []
        self.saved_asleep: list[np.ndarray] = []
        for start in starts:
            mj.mj_resetData(m, d)
            x, y, z, qx, qy, qz, qw = start.base
            d.qpos[base:base + 7] = [x, y, z, qw, qx, qy, qz]
            for address, q in zip(self.qpos_address, start.joints):
                d.qpos[address] = q
            for address, pose in zip(self.object_joints, start.objects):
                x, y, z, qx, qy, qz, qw = pose
                d.qpos[address:address + 7] = [x, y, z, qw, qx, qy, qz]
            mj.mj_forward(m, d)
            state = np.empty(mj.mj_stateSize(m, self.state_spec))
            mj.mj_getState(m, d, state, self.state_spec)
            self.saved.append(state)
            self.saved_asleep.append(d.tree_asleep.copy())  # mj_setState does not store which trees sleep

    rendering = True

    def restore(self, start: int) -> None:
        self.mj.mj_setState(self.model, self.data, self.saved[start], self.state_spec)
        self.data.tree_asleep[:] = self.saved_asleep[start]

    def hold(self, steps: int) -> None:
        self.data.ctrl[:] = 0.0
        for _ in range(steps):
            self.mj.mj_step(self.model, self.data)

    def probe(self) -> dict[str, Any]:
        mj, m, d = self.mj, self.model, self.data
        mj.mj_forward(m, d)
        body = lambda name: mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, name)
        return {"base": d.xpos[body("base_link")].copy(), "torso_z": float(d.xpos[body("torso_lift_link")][2]),
                "objects": np.array([d.xpos[body(n)] for n in self.object_names])}

    def branch(self, start: int, dof: int, values: np.ndarray) -> np.ndarray:
        mj, m, d = self.mj, self.model, self.data
        started = time.perf_counter()
        self.restore(start)
        restored = time.perf_counter()
        for value in values:
            d.ctrl[:] = 0.0
            d.ctrl[self.actuators[dof]] = value * self.velocities[dof]
            for _ in range(self.steps_per_action):
                mj.mj_step(m, d)
        simulated = time.perf_counter()
        image = np.empty(0)
        if self.rendering:
            mj.mj_forward(m, d)
            self.renderer.update_scene(d, camera="eyes_camera", scene_option=self.scene_option)
            image = self.renderer.render()
        self.stage_s.add(started, restored, simulated, time.perf_counter())
        return image

    def end_state(self) -> dict[str, np.ndarray]:
        """The base pose (x, y, z, qx, qy, qz, qw, as scpcore's), the DOFs' positions and the objects' poses now."""
        mj, m, d = self.mj, self.model, self.data
        mj.mj_forward(m, d)

        def pose(name: str) -> np.ndarray:
            body = mj.mj_name2id(m, mj.mjtObj.mjOBJ_BODY, name)
            w, x, y, z = d.xquat[body]
            return np.concatenate([d.xpos[body], [x, y, z, w]])

        return {"base": pose("base_link"), "joints": np.array([d.qpos[a] for a in self.qpos_address]),
                "objects": np.array([pose(n) for n in self.object_names]).reshape(-1, 7)}

    def solver_work(self, start: int, dof: int, values: np.ndarray) -> dict[str, float]:
        """Constraint rows (nefc) and solver iterations per step over one branch, untimed."""
        mj, m, d = self.mj, self.model, self.data
        self.restore(start)
        rows = iterations = steps = 0
        for value in values:
            d.ctrl[:] = 0.0
            d.ctrl[self.actuators[dof]] = value * self.velocities[dof]
            for _ in range(self.steps_per_action):
                mj.mj_step(m, d)
                rows += int(d.nefc)
                iterations += int(d.solver_niter[0])
                steps += 1
        return {"rows_per_step": rows / steps, "iterations_per_step": iterations / steps}

    def close(self) -> None:
        self.renderer.close()


class ScpcoreProbe:
    """scpcore measured through the same restore / hold / probe calls as the peers."""

    name = "scpcore"

    def __init__(self, model: scpcore.Model, states: np.ndarray) -> None:
        self.model, self.states = model, states
        self.world = scpcore.World(model)
        self.torso = model.body_names.index("torso_lift_link")

    def restore(self, start: int) -> None:
        self.world.set_state(self.states[start].tobytes())

    def hold(self, steps: int) -> None:
        for _ in range(steps // self.model.steps_per_action):
            self.world.step(np.zeros(self.model.dof_count))

    def probe(self) -> dict[str, Any]:
        return {"base": self.world.body_pose(self.model.root_body_id)[:3],
                "torso_z": float(self.world.body_pose(self.torso)[2]),
                "objects": self.world.object_poses()[:, :3]}


# What every system must keep over 1 s of holding still from each checked start.
SANITY_BOUNDS_MM = {"base drift": 1.0, "object drift": 1.0, "torso sink": 1.0}


def sanity(system: Any, starts: int, seconds: float = 1.0) -> dict[str, float]:
    """Largest base drift (horizontal), object displacement and torso height loss, in mm, over `seconds` of
    holding every DOF at zero velocity from each of the first `starts` start states."""
    worst = dict.fromkeys(SANITY_BOUNDS_MM, 0.0)
    for start in range(starts):
        system.restore(start)
        before = system.probe()
        system.hold(int(round(seconds / DT)))
        after = system.probe()
        worst["base drift"] = max(worst["base drift"], 1e3 * float(np.linalg.norm(after["base"][:2] - before["base"][:2])))
        if len(before["objects"]):
            moved = np.linalg.norm(after["objects"] - before["objects"], axis=1).max()
            worst["object drift"] = max(worst["object drift"], 1e3 * float(moved))
        worst["torso sink"] = max(worst["torso sink"], 1e3 * (before["torso_z"] - after["torso_z"]))
    return worst


def sane(figures: dict[str, float]) -> bool:
    return all(figures[k] < bound for k, bound in SANITY_BOUNDS_MM.items())


def time_peer(peer: Any, plan: dict[str, np.ndarray], features: Any = None, settle_steps: int = 0) -> float:
    """Seconds for a peer to run every SC-experiment of the plan (both branches; with features, the VGG16
    distance of each pair too, one pair at a time as a plain loop would), after holding each start the plan
    uses still for settle_steps (the settle scpcore's sampler gives each trial's start)."""
    started = time.perf_counter()
    if settle_steps:
        for start in np.unique(plan["start_index"]):
            peer.restore(int(start))
            peer.hold(settle_steps)
    for i in range(len(plan["dofs"])):
        start, dof = int(plan["start_index"][i]), int(plan["dofs"][i])
        first = peer.branch(start, dof, plan["values"][i])
        second = peer.branch(start, dof, plan["values"][i][plan["permutations"][i]])
        if features is not None:
            f = features.features(np.stack([first, second]))
            float(((f[0] - f[1]) ** 2).sum())
    return time.perf_counter() - started


PEERS = {"pybullet": PybulletPeer, "mujoco": MujocoPeer}


def peer_process_main(connection: Any, system: str, poses: list[StartPose], plan: dict[str, np.ndarray],
                      settle_steps: int) -> None:
    """One copy of a peer in its own process (pybullet and MuJoCo's Python loops hold the GIL, so all-core
    figures need processes): builds the peer, says it is ready, then times its share of the plan on each
    'run' until 'close'."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    model = scpcore.Model("fetch", "apartment")
    peer = PEERS[system](model)
    peer.prepare(poses)
    connection.send("ready")
    while connection.recv() == "run":
        connection.send(time_peer(peer, plan, settle_steps=settle_steps))
    peer.close()


class PeerProcesses:
    """N processes, each with its own copy of a peer and an equal share of the plan, started together."""

    def __init__(self, system: str, processes: int, poses: list[StartPose], plan: dict[str, np.ndarray],
                 settle_steps: int = 0) -> None:
        import multiprocessing

        context = multiprocessing.get_context("spawn")  # no fork of a process holding GL contexts and threads
        self.connections, self.processes = [], []
        for index in range(processes):
            share = {k: (v[index::processes] if k != "seeds" else v) for k, v in plan.items()}
            parent, child = context.Pipe()
            process = context.Process(target=peer_process_main, args=(child, system, poses, share, settle_steps),
                                      daemon=True)
            process.start()
            self.connections.append(parent)
            self.processes.append(process)
        for connection in self.connections:
            if connection.recv() != "ready":
                raise RuntimeError(f"a {system} process did not start")

    def run(self) -> float:
        """Wall-clock seconds until every process has run its share."""
        started = time.perf_counter()
        for connection in self.connections:
            connection.send("run")
        for connection in self.connections:
            connection.recv()
        return time.perf_counter() - started

    def close(self) -> None:
        for connection in self.connections:
            connection.send("close")
        for process in self.processes:
            process.join(timeout=30)
