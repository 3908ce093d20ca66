"""What an SCP-guided RL experiment is: its conditions, its parameters (the learner's among them) and the
pre-registered decision rule's constants."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..errors import InvalidArgumentError

# (a) every DOF, (b) the k lowest-SCP DOFs, (c) the k highest-SCP DOFs, (d) the k DOFs that move the gripper fastest
# in free space (forward kinematics' answer), (e) k DOFs at random, new for each seed.
CONDITIONS = ("all", "scp_low", "scp_high", "kinematic", "random")
# The contrasts tested, each (condition, reference): SCP's choice against each alternative.
CONTRASTS = (("scp_low", "all"), ("scp_low", "scp_high"), ("scp_low", "kinematic"), ("scp_low", "random"))
# The off-policy learners the runs may use, each with hindsight experience replay, by library: stable-baselines3
# and sb3-contrib on torch (.[rl]); sbx on jax (.[rl-jax]): SAC, TQC, CrossQ (Bhatt et al. 2024: batch
# renormalisation, no target networks) and DroQ (Hiraoka et al. 2022: SAC with dropout and layer norm in the
# critics, made for many gradient steps per environment step).
LEARNERS = {"sb3": ("sac", "tqc"), "sbx": ("sac", "tqc", "crossq", "droq")}


@dataclass
class RlParameters:
    """Every setting of an SCP-guided RL experiment (`scp-bench rl`): the task, the conditions' k and seeds, the
    learner and its sizes, the environment's model options, the SCP run that ranks the DOFs and the gate; recorded
    with the run."""

    # The environment's model (engine.model_spec): None: the task's options (scpcore.envs.gym.environment_preset:
    # the robot file's drives, velocity actions, the task's solver); RlParameters.of takes them by name.
    model: Any = None
    task: str = "reach_point"      # a goal-conditioned task (scpcore.engine.options.goal_conditioned_task_names)
    reward_type: str = "sparse"
    k: int = 4                     # DOFs in conditions (b)-(e)
    steps: int = 30_000            # environment steps per run (v2's reach: where the fixed-start pilot passes)
    checkpoints: int = 5           # deterministic evaluations, every steps / checkpoints
    seeds: int = 8
    eval_starts: int = 100         # held-out evaluations, seeds eval_seed + j (fresh starts, or goals of a fixed one)
    eval_seed: int = 1_000_000
    # Training starts: a bank of B (entry j: the fresh start of seed start_bank_seed + j). B = 1 is FetchReach's
    # set-up, one initial state, evaluated there with held-out goals; per seed (v2), seed s trains and is evaluated
    # on its own bank (start_bank_seed s * B), the same in every condition, so the experiment still averages over
    # starts.
    start_bank_size: int = 1
    start_bank_per_seed: bool = True
    threads: int = 1               # engine threads per run
    scp: str | None = None         # scp.json to rank DOFs by; None: run one (scp/ in the directory)
    scp_trials: int = 200
    scp_features: str = "vgg16"
    kinematic_starts: int = 20     # task starts the gripper speeds are averaged over
    gate_success: float = 0.8      # condition (a)'s mean final success for the comparison to count
    equivalence_margin: float = 0.05  # TOST margin on the AUC difference
    # The learner: SAC + HER with rl-baselines3-zoo's FetchReach settings (TQC: sb3-contrib's, as the zoo runs it).
    algorithm: str = "sac"         # one of LEARNERS[library]
    library: str = "sb3"           # "sb3" (torch: stable-baselines3, sb3-contrib) or "sbx" (jax)
    # Environments stepped in one engine call per learner step; the gradient steps per call grow with them, so
    # that gradient_steps stays per environment step.
    envs_per_learner: int = 1
    learning_rate: float = 1e-3
    gamma: float = 0.95
    batch_size: int = 256
    learning_starts: int = 1000
    buffer_size: int = 1_000_000
    net_arch: tuple[int, ...] = (64, 64)  # hidden layers of actor and critics; (): the learner's own default
    n_sampled_goal: int = 4
    tau: float = 0.005             # target network update rate (SB3's default; the zoo's harder Fetch tasks: 0.05)
    n_critics: int = 2             # critic networks (the zoo's TQC FetchReach: 1)
    gradient_steps: int = 1        # gradient steps per environment step
    # The environment (0.14, issue 38): grip-limited action scales ("grip"; "none": 1 each), rewards normalised as
    # the zoo does.
    action_scales: str = "grip"
    norm_reward: bool = True
    gate_first: bool = True        # run condition all first; the others only if it passes the gate
    quick: bool = False

    @classmethod
    def quick_version(cls, **changes: Any) -> "RlParameters":
        """Minutes, for CI: 2 seeds, 600 steps per run, 10 evaluation starts, a 10-trial pixel-distance SCP run,
        every condition run whatever the gate says."""
        return cls.of(**{**dict(steps=600, seeds=2, eval_starts=10, scp_trials=10, scp_features="pixel",
                                kinematic_starts=4, batch_size=64, learning_starts=100,
                                gate_first=False, quick=True),
                         **changes})

    @classmethod
    def of(cls, **settings: Any) -> "RlParameters":
        """Parameters from flat settings: the experiment's own by name, and any model option (robot="jackrabbot",
        solver="direct", ...; None: the task's) applied to the task's options (or to model=, where given)."""
        from ..engine.model_spec import split_model_settings
        from ..envs.gym import environment_preset

        preset = environment_preset(settings.get("task", cls.task))
        spec, rest = split_model_settings(settings, preset)
        return cls(model=None if spec == preset else spec, **rest)

    @classmethod
    def from_stored(cls, data: dict[str, Any]) -> "RlParameters":
        """The parameters as run.json (or a cluster actor) receives them, JSON lists back to tuples; a run made
        before 0.14 (no "action_scales") ran the default solver, unit scales and unnormalised rewards; one before
        v2's per-seed starts (no "start_bank_per_seed") every seed on the bank of seeds 0..B-1."""
        before: dict[str, Any] = {} if "start_bank_per_seed" in data else {"start_bank_per_seed": False}
        if "action_scales" not in data:
            before.update(solver="sequential_impulse", action_scales="none", norm_reward=False, gate_first=False)
        return cls.of(**{**before, **data, "net_arch": tuple(data["net_arch"])})

    @property
    def model_spec(self) -> Any:
        """The environment's model options: model if set, else the task's (scpcore.envs.gym.environment_preset)."""
        from ..envs.gym import environment_preset

        return self.model if self.model is not None else environment_preset(self.task)

    def make_model(self) -> Any:
        """The model every run of these parameters steps."""
        from ..engine.model import Model

        return Model(spec=self.model_spec)

    @property
    def starts(self) -> str:
        """The task's start distribution (a name of scpcore.engine.starts.START_DISTRIBUTIONS)."""
        from ..envs.gym import RL_STARTS

        return RL_STARTS.get(self.task, "reach")

    def start_bank_seed(self, seed: int) -> int:
        """The first engine-seed index of seed `seed`'s training bank."""
        return seed * self.start_bank_size if self.start_bank_per_seed else 0

    @property
    def fixed_start(self) -> bool:
        """Each run from one start (evaluated there with held-out goals), not from a bank (evaluated on fresh
        starts)."""
        return self.start_bank_size == 1

    def task_sizing(self) -> dict[str, Any]:
        """The registered ids' sizing of the task (push: object distance, goal range; scpcore.envs.gym)."""
        from ..envs.gym import TASK_SIZING

        return dict(TASK_SIZING.get(self.task, {}))

    def scales_of(self, model: Any, dofs: list[str]) -> list[float] | None:
        """The acting DOFs' action scales (None: 1 each)."""
        if self.action_scales == "none":
            return None
        from ..envs.scales import action_scales_for

        return action_scales_for(model, dofs)

    def validate(self, dof_count: int) -> None:
        """InvalidArgumentError, naming the parameter and what it accepts, for the first value out of range (k
        against the model's dof_count)."""
        if self.seeds < 2:
            raise InvalidArgumentError(f"seeds: at least 2 per condition, got {self.seeds}")
        if not 1 <= self.k < dof_count:
            raise InvalidArgumentError(f"k: expected 1 <= k < {dof_count} (the robot's DOFs), got {self.k}")
        if self.checkpoints < 1 or self.steps < self.checkpoints:
            raise InvalidArgumentError(f"checkpoints: expected 1 <= checkpoints <= steps, got {self.checkpoints}")
        # HER samples finished episodes only: every environment of a learner must have ended one first.
        episodes = 50 * self.envs_per_learner
        last_checkpoint = self.steps // self.checkpoints * self.checkpoints
        if self.learning_starts <= episodes or self.learning_starts >= last_checkpoint:
            raise InvalidArgumentError(f"learning_starts: expected more than an episode per environment (50 x "
                                       f"{self.envs_per_learner} steps) and fewer than steps, got "
                                       f"{self.learning_starts}")
        if self.reward_type not in ("sparse", "dense"):
            raise InvalidArgumentError(f"reward_type: expected 'sparse' or 'dense', got {self.reward_type!r}")
        if self.library not in LEARNERS:
            raise InvalidArgumentError(f"library: expected one of {', '.join(LEARNERS)}, got {self.library!r}")
        if self.algorithm not in LEARNERS[self.library]:
            raise InvalidArgumentError(f"algorithm: expected one of {', '.join(LEARNERS[self.library])} with library "
                                       f"{self.library!r}, got {self.algorithm!r}")
        if self.envs_per_learner < 1:
            raise InvalidArgumentError(f"envs_per_learner: at least 1, got {self.envs_per_learner}")
        if not 0.0 < self.tau <= 1.0:
            raise InvalidArgumentError(f"tau: expected 0 < tau <= 1, got {self.tau}")
        if self.n_critics < 1 or self.gradient_steps < 1:
            raise InvalidArgumentError(f"n_critics and gradient_steps: at least 1, got {self.n_critics} and "
                                       f"{self.gradient_steps}")
        if self.action_scales not in ("grip", "none"):
            raise InvalidArgumentError(f"action_scales: expected 'grip' or 'none', got {self.action_scales!r}")
        if self.start_bank_size < 1:
            raise InvalidArgumentError(f"start_bank_size: at least 1, got {self.start_bank_size}")
        if self.eval_starts < 1 or self.kinematic_starts < 1:
            raise InvalidArgumentError("eval_starts and kinematic_starts: at least 1")
