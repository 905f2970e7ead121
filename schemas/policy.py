"""The SAC training configuration and the provenance file shipped beside every trained policy."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

from schemas.layout import ArmGeometry, RewardWeights, Timing
from schemas.task import TaskVariation

POLICY_SCHEMA_VERSION = "1.0.0"


class TrainConfig(BaseModel):
    """How a reaching policy is trained (stable-baselines3 SAC). Field descriptions are the CLI help."""

    model_config = ConfigDict(extra="forbid")

    schema_version: str = POLICY_SCHEMA_VERSION
    total_steps: int = Field(500_000, ge=1, description="environment steps, summed over the parallel envs")
    seed: int = Field(0, description="seeds the envs, the networks and the replay sampling")
    n_envs: int = Field(
        4, ge=1, le=64, description="parallel envs (DummyVecEnv: one process, batched policy)"
    )
    learning_rate: float = Field(
        1e-3, gt=0, description="learning rate until the first learning_rate_steps entry"
    )
    learning_rate_steps: list[tuple[int, float]] = Field(
        default_factory=lambda: [(225_000, 3e-4), (400_000, 1e-4)],
        description="(from this step on, this learning rate): a fast start, then finer steps for millimetre precision",
    )
    batch_size: int = Field(256, ge=8)
    buffer_size: int = Field(300_000, ge=1000)
    learning_starts: int = Field(2_000, ge=0)
    gamma: float = Field(0.95, gt=0, lt=1, description="short horizon: tracking needs no long-term credit")
    tau: float = Field(0.01, gt=0, le=1)
    train_freq: int = Field(
        1, ge=1, description="vec-env steps between updates (each vec step = n_envs frames)"
    )
    gradient_steps: int = Field(1, ge=1)
    net_arch: list[int] = Field(default_factory=lambda: [256, 256])
    torch_threads: int = Field(
        1, ge=1, description="1 is fastest on 2 shared cores: OpenMP threads spin when the cores are busy"
    )
    layout: str = "circle8"
    desk_height_m: float = 0.9
    arm: ArmGeometry = Field(default_factory=ArmGeometry)
    timing: Timing = Field(default_factory=Timing)
    reward_weights: RewardWeights = Field(default_factory=RewardWeights)
    variation: TaskVariation | None = Field(default_factory=TaskVariation)
    action_scale_rad: float = Field(0.05, gt=0, le=0.5)
    initial_noise_rad: float = Field(0.02, ge=0)
    eval_every_steps: int = Field(5_000, ge=100, description="evaluate the deterministic policy on circle8")
    checkpoint_every_steps: int = Field(25_000, ge=100)


class PolicyProvenance(BaseModel):
    """Written beside a policy zip: how it was made and how well it tracks."""

    model_config = ConfigDict(extra="forbid")

    schema_version: str = POLICY_SCHEMA_VERSION
    policy_file: str
    policy_sha256: str
    command: str = Field(description="the command that remakes this policy")
    config: TrainConfig
    steps_trained: int
    wall_time_s: float
    package_versions: dict[str, str]
    code_revision: str
    created_utc: str
    evaluation: dict[str, float] = Field(
        default_factory=dict, description="tracking figures of the final policy"
    )
    learning_curve: list[dict[str, float]] = Field(default_factory=list)
