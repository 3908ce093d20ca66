"""The benchmark's peers are set up to hold still like scpcore does (run where `.[bench]` is installed)."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import scpcore
from scpcore.bench import peers
from scpcore.engine.pool import Pool
from scpcore.engine.starts import start_seed

# benchmarks/ holds the benchmark studies' scripts (env_bench's pybullet push env among them), not a package.
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))


@pytest.fixture(scope="module")
def fetch_starts() -> tuple[scpcore.Model, np.ndarray]:
    model = scpcore.Model("fetch", "apartment")
    with Pool(model, num_threads=1) as pool:
        states = pool.sample_starts(np.array([start_seed(0, t) for t in range(3)], dtype=np.uint64))
    return model, states


def test_the_peers_exclude_the_link_pairs_scpcore_never_collides(fetch_starts) -> None:
    model, _ = fetch_starts
    pairs = {frozenset(pair) for pair in peers.never_colliding_link_pairs(model)}
    # touching in the zero pose, and a link riding on the base against the link across the torso joint
    assert frozenset(("shoulder_lift_link", "torso_lift_link")) in pairs
    assert frozenset(("torso_fixed_link", "torso_lift_link")) in pairs
    # two arm links several joints apart may collide
    assert frozenset(("gripper_link", "shoulder_pan_link")) not in pairs


@pytest.mark.parametrize("peer_class", ["PybulletPeer", "MujocoPeer"])
def test_each_peer_holds_its_robot_and_objects_still_like_scpcore(fetch_starts, peer_class: str) -> None:
    pytest.importorskip("pybullet" if peer_class == "PybulletPeer" else "mujoco")
    model, states = fetch_starts
    peer = getattr(peers, peer_class)(model)
    try:
        peer.prepare(peers.start_poses(model, states))
        figures = peers.sanity(peer, len(states))
    finally:
        peer.close()
    assert peers.sane(figures), figures
    assert peers.sane(peers.sanity(peers.ScpcoreProbe(model, states), len(states)))


def test_the_pybullet_push_env_observes_the_gripper_and_object_where_scpcore_does(fetch_starts) -> None:
    pytest.importorskip("pybullet")
    from pybullet_push_env import PybulletPushEnv, reach_starts
    from scipy.spatial.transform import Rotation

    model, _ = fetch_starts
    arm = [d for d in model.dof_names if d not in ("r_wheel_joint", "l_wheel_joint", "torso_lift_joint")]
    starts = reach_starts(model, 3)
    env = PybulletPushEnv(arm, starts)
    world = scpcore.World(model)
    k = len(arm)
    for seed in range(3):
        observation, _ = env.reset(seed=seed)
        world.set_state(starts[env.start].tobytes())
        base = world.body_pose(model.root_body_id)
        to_base = Rotation.from_quat(base[3:]).inv()
        hand = to_base.apply(world.body_pose(model.gripper_body_id)[:3] - base[:3])
        objects = to_base.apply(world.object_poses()[:, :3] - base[:3])
        np.testing.assert_allclose(observation[:k], world.joint_positions()[[model.dof_index(d) for d in arm]],
                                   atol=1e-6)
        np.testing.assert_allclose(observation[2 * k:2 * k + 3], hand, atol=1e-3)
        # the task object is the one nearest the gripper, as in scpcore's task
        nearest = objects[np.argmin(np.linalg.norm(objects - hand, axis=1))]
        np.testing.assert_allclose(observation[2 * k + 3:2 * k + 6], nearest, atol=1e-3)
        assert 0.05 - 1e-9 <= np.linalg.norm(observation[-3:][:2]) <= 0.10 + 1e-9  # object - goal
    env.close()


def test_the_mujoco_peer_plays_0_1_s_actions_at_any_step_and_reads_its_end_state_as_scpcore_lays_it_out(
        fetch_starts) -> None:
    pytest.importorskip("mujoco")
    model, states = fetch_starts
    peer = peers.MujocoPeer(model, dt=1 / 480)
    try:
        assert peer.steps_per_action == 48
        peer.rendering = False
        peer.prepare(peers.start_poses(model, states))
        torso = model.dof_index("torso_lift_joint")
        peer.restore(0)
        before = peer.end_state()
        time_before = peer.data.time
        peer.branch(0, torso, np.array([1.0]))
        after = peer.end_state()
        assert peer.data.time - time_before == pytest.approx(0.1)
    finally:
        peer.close()
    assert after["base"].shape == (7,) and after["joints"].shape == (model.dof_count,)
    assert after["objects"].shape == (model.object_count, 7)
    assert after["joints"][torso] - before["joints"][torso] > 0.003  # the torso rose
    assert np.allclose(np.linalg.norm(after["base"][3:]), 1.0)
