"""A tiny real SAC run end to end: train, checkpoint, resume, provenance, load back."""

import json

from generators.envs.reaching_v0 import OBSERVATION_SIZE
from generators.policy_io import load_policy
from generators.train import main, run
from schemas.policy import PolicyProvenance, TrainConfig


def _tiny(**kw):
    return TrainConfig(
        total_steps=400,
        learning_rate_steps=[(300, 3e-4)],
        n_envs=2,
        learning_starts=100,
        batch_size=32,
        buffer_size=5000,
        net_arch=[32, 32],
        eval_every_steps=200,
        checkpoint_every_steps=200,
        **kw,
    )


def test_tiny_training_run_writes_a_loadable_policy_with_provenance(tmp_path):
    policy_path = run(_tiny(), tmp_path, progress_bar=False, command="pytest")
    provenance = PolicyProvenance.model_validate(
        json.loads(policy_path.with_suffix(".provenance.json").read_text())
    )
    assert provenance.steps_trained >= 400
    assert provenance.config.total_steps == 400
    assert {"h0.90_mean_error_cm", "h0.75_mean_error_cm", "h1.05_mean_error_cm"} <= set(provenance.evaluation)
    assert provenance.package_versions["stable-baselines3"]
    assert len(provenance.learning_curve) >= 2
    assert (tmp_path / "learning_curve.csv").read_text().startswith("steps,")
    _, prov = load_policy(policy_path, OBSERVATION_SIZE)
    assert prov["policy_sha256"] == provenance.policy_sha256


def test_resume_continues_from_the_checkpoint(tmp_path):
    run(_tiny(), tmp_path, progress_bar=False)
    run(_tiny().model_copy(update={"total_steps": 600}), tmp_path, resume=True, progress_bar=False)
    provenance = json.loads((tmp_path / "policy.provenance.json").read_text())
    assert provenance["steps_trained"] >= 600


def test_cli_rejects_bad_config_with_exit_2_and_one_message(tmp_path, capsys):
    assert main(["--total-steps", "0", "--out", str(tmp_path)]) == 2
    assert "total_steps: Input should be greater than or equal to 1" in capsys.readouterr().err
    assert not (tmp_path / "checkpoints").exists()


def test_learning_rate_schedule_is_piecewise_constant():
    from generators.train import learning_rate_at

    config = TrainConfig(learning_rate=1e-3, learning_rate_steps=[(100, 3e-4), (200, 1e-4)])
    assert [learning_rate_at(config, s) for s in (0, 99, 100, 199, 200, 10**6)] == [
        1e-3,
        1e-3,
        3e-4,
        3e-4,
        1e-4,
        1e-4,
    ]
