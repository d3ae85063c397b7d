"""Whether a replay's model is the one a bag was recorded with.

A bag says what made it in its custom data (`model.fingerprint`: the package version and the
simulator's model hash, written by `tbm-rig experiment`). The replay's model (`replay.run_parameters`
and the bag's vibration model) is hashed the same way; when the two differ, or the bag records no
hash (a bag older than that record), the model column is not the model that simulated the
measurement, and `tbm-rig analyse` says so in one line.
"""

from __future__ import annotations

from dataclasses import dataclass

import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis.recorded import RecordedRun
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.fingerprint import MODEL_HASH_KEY, VERSION_KEY, model_hash, package_version

SHOWN_HEX = 16
"""Hex digits of a hash shown in the line (of 64; the bag's metadata.yaml holds all of them)."""


@dataclass(frozen=True)
class ModelCheck:
    replay_hash: str
    replay_version: str
    recorded_hash: str | None       # None: the bag records no model hash
    recorded_version: str | None

    @property
    def same(self) -> bool:
        return self.recorded_hash == self.replay_hash

    def finding(self) -> str | None:
        """The one line `tbm-rig analyse` prints, None when the replay's model is the recording's."""
        if self.same:
            return None
        replay = f"replay {self.replay_hash[:SHOWN_HEX]} (tbm_rig_ros {self.replay_version})"
        if self.recorded_hash is None:
            return (f"model of the recording unknown: the bag records no {MODEL_HASH_KEY} (an old bag, "
                    f"tbm_rig_ros {self.recorded_version or 'version not recorded'}); {replay}; "
                    "the model column may not be the model that made the measurement")
        return (f"model differs from the recording's: {MODEL_HASH_KEY} recorded {self.recorded_hash[:SHOWN_HEX]} "
                f"(tbm_rig_ros {self.recorded_version or 'version not recorded'}), {replay}; "
                "the model column is not the model that made the measurement")


def model_check(run: RecordedRun, params: RigParameters) -> ModelCheck:
    """The replay's model `params` (with the run's vibration model) against the run's record."""
    vibration_model = "dynamics" if rp.uses_dynamics(run) else "excitation"
    return ModelCheck(model_hash(params, vibration_model), package_version(),
                      run.custom_data.get(MODEL_HASH_KEY), run.custom_data.get(VERSION_KEY))
