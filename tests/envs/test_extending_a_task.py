"""docs/extending.md's task recipe, followed in a scratch copy of the repository: a task file in
cpp/src/envs/tasks/ and its two lines in task_registry.cpp, nothing else, builds a library whose task reaches
gymnasium.make by its id, with the solver and id its registration declares (slow: a build of the library)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("gymnasium")

ROOT = Path(__file__).resolve().parents[2]

# A goal-conditioned task: lift the grip point 10 cm, declared as the recipe says, with a registration of its own.
TASK_FILE = r"""
#include "envs/task.h"

namespace scp {
namespace {

class LiftHand final : public TaskRules {
public:
    std::optional<Eigen::Vector3d> choose_goal(World& world, int, uint64_t) const override {
        return grip_point(world) + Eigen::Vector3d(0.0, 0.0, 0.10);
    }
    double reward(const World& world, const Episode& episode, bool* success) const override {
        const double distance = (grip_point(world) - episode.goal).norm();
        *success = distance < 0.05;
        return -distance;
    }
};

}  // namespace

extern const TaskDefinition lift_hand_task{
    "lift_hand", "lift the grip point 10 cm; reward -|gripper - goal|; success: within 5 cm", true, false,
    [](const Model&, const TaskOptions&) -> std::unique_ptr<TaskRules> { return std::make_unique<LiftHand>(); },
    [] {
        TaskRegistration registration;
        registration.solver = SCP_SOLVER_DIRECT;
        registration.id_robots = "Fetch";
        return registration;
    }()};

}  // namespace scp
"""

PROBE = """
import json, gymnasium
import scpcore.envs.gym as gym
env = gymnasium.make("scpcore/ApartmentFetchLiftHand-v2", start_bank_size=1)
observation, _ = env.reset(seed=0)
observation, reward, terminated, truncated, info = env.step(env.action_space.sample() * 0)
print(json.dumps({"tasks": list(gym.TASK_REGISTRATIONS), "solver": gym.RL_SOLVERS["lift_hand"],
                  "ids": [i for i in gym.ENV_IDS if "LiftHand" in i], "reward": float(reward),
                  "desired": [float(v) for v in observation["desired_goal"]]}))
"""


@pytest.mark.slow
def test_a_task_added_as_the_recipe_says_reaches_gymnasium_make(tmp_path: Path) -> None:
    listed = subprocess.run(["git", "-C", str(ROOT), "ls-files", "CMakeLists.txt", "cpp", "cmake"],
                            capture_output=True, text=True)
    if listed.returncode != 0:
        pytest.skip("the tests do not lie in a git checkout")
    scratch = tmp_path / "scpcore"
    for name in listed.stdout.split():
        (scratch / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, scratch / name)
    # The recipe: the task's file, and the extern declaration and kTasks entry in the registry.
    (scratch / "cpp" / "src" / "envs" / "tasks" / "lift_hand.cpp").write_text(TASK_FILE)
    registry = scratch / "cpp" / "src" / "envs" / "task_registry.cpp"
    text = registry.read_text()
    text = text.replace("extern const TaskDefinition push_clear_task;",
                        "extern const TaskDefinition push_clear_task;\nextern const TaskDefinition lift_hand_task;")
    text = text.replace("&push_clear_task}", "&push_clear_task, &lift_hand_task}")
    assert "lift_hand_task}" in text, "the registry's kTasks no longer reads as the recipe says"
    registry.write_text(text)
    build = tmp_path / "build"
    for command in (["cmake", "-S", str(scratch), "-B", str(build), "-G", "Ninja", "-DCMAKE_BUILD_TYPE=Release"],
                    ["cmake", "--build", str(build), "--target", "scpcore"]):
        done = subprocess.run(command, capture_output=True, text=True,
                              env={**os.environ, "CCACHE_BASEDIR": str(tmp_path)})
        assert done.returncode == 0, (done.stdout + done.stderr)[-4000:]
    probe = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                           env={**os.environ, "SCPCORE_LIBRARY": str(build / "libscpcore.so")})
    assert probe.returncode == 0, probe.stderr
    found = json.loads(probe.stdout.strip().splitlines()[-1])
    assert found["tasks"][-1] == "lift_hand" and found["solver"] == "direct"
    assert found["ids"] == ["scpcore/ApartmentFetchLiftHand-v2", "scpcore/ApartmentFetchLiftHandDense-v2",
                            "scpcore/ApartmentFetchLiftHandShaped-v2"]
    assert found["reward"] == -1.0  # sparse: not yet there
