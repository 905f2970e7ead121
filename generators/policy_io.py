"""Loading a trained policy (and its provenance) with a clear error for a missing, corrupt or foreign file."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import numpy as np
from pydantic import ValidationError

from motionsets.store import MotionsetsError, sha256_file
from schemas.policy import PolicyProvenance

#: The policy every generator uses unless told otherwise, shipped in the package, and its provenance.
POLICY_DIR = Path(__file__).parent / "policies"
BUNDLED_POLICY = POLICY_DIR / "reaching_sac_v0.zip"
BUNDLED_PROVENANCE = POLICY_DIR / "reaching_sac_v0.provenance.json"
#: Torch threads of a rollout's policy call: a batch of a few dozen observations gains nothing from more, and
#: more threads spin against any other job on the machine (the main command took 26 s instead of 9 s beside one).
ROLLOUT_TORCH_THREADS = 1


class PolicyError(MotionsetsError, ValueError):
    """A policy file that cannot be used."""


def provenance_path(policy_path: Path) -> Path:
    return policy_path.with_suffix(".provenance.json")


def check_policy_file(policy_path: Path) -> None:
    """Raise :class:`PolicyError` for a missing file or one that is no stable-baselines3 zip (cheap: no torch)."""
    if not policy_path.is_file():
        raise PolicyError(f"policy file {policy_path} does not exist")
    if not zipfile.is_zipfile(policy_path):
        raise PolicyError(
            f"policy file {policy_path} is not a stable-baselines3 zip (corrupt or another format)"
        )


def read_provenance(policy_path: Path) -> PolicyProvenance | None:
    """The provenance file beside ``policy_path`` (None if it has none); reads JSON only, imports no torch."""
    prov_path = provenance_path(Path(policy_path))
    if not prov_path.is_file():
        return None
    try:
        return PolicyProvenance.model_validate(json.loads(prov_path.read_text()))
    except (json.JSONDecodeError, ValidationError) as error:
        raise PolicyError(f"policy provenance {prov_path} is invalid:\n{error}") from error


def load_policy(policy_path: Path, expected_observation_size: int):
    """The SAC policy in ``policy_path`` and its provenance (as a dict; ``None`` if it has no provenance file).

    The file's SHA-256 is checked against its provenance, so a policy changed after it was evaluated is refused.
    """
    from stable_baselines3 import SAC

    policy_path = Path(policy_path)
    check_policy_file(policy_path)
    provenance = read_provenance(policy_path)
    prov_path = provenance_path(policy_path)
    if provenance is not None:
        digest = sha256_file(policy_path)
        if digest != provenance.policy_sha256:
            raise PolicyError(
                f"policy file {policy_path} does not match its provenance {prov_path} "
                f"(sha256 {digest[:12]}... != {provenance.policy_sha256[:12]}...): it was changed or corrupted"
            )
    try:
        model = SAC.load(policy_path, device="cpu")
    except Exception as error:
        raise PolicyError(
            f"policy file {policy_path} could not be loaded: {type(error).__name__}: {error}"
        ) from None
    size = model.observation_space.shape
    if size != (expected_observation_size,):
        raise PolicyError(
            f"policy file {policy_path} expects observations of shape {size}, this env gives "
            f"({expected_observation_size},): it was trained for another environment version"
        )
    return model, (provenance.model_dump(mode="json", exclude={"learning_curve"}) if provenance else None)


class DeterministicActor:
    """``predict(obs_batch)`` of a SAC model's actor without SB3's per-call checks: the same actions, less
    overhead per control step (it matters when a rollout queries the policy 100 times per simulated second)."""

    def __init__(self, model, torch_threads: int = ROLLOUT_TORCH_THREADS):
        import torch

        torch.set_num_threads(torch_threads)
        self._torch = torch
        self.actor = model.actor
        self.actor.set_training_mode(False)
        low, high = model.action_space.low, model.action_space.high
        # SAC's actor outputs tanh-squashed actions in [-1, 1]; SB3 rescales them to the action space
        self._scale, self._offset = (high - low) / 2.0, (high + low) / 2.0

    def predict(self, observations, deterministic: bool = True):
        torch = self._torch
        with torch.no_grad():
            batch = torch.as_tensor(np.asarray(observations, dtype=np.float32))
            actions = self.actor(batch, deterministic=True).numpy()
        return actions * self._scale + self._offset, None
