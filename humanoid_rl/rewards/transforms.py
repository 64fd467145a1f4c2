"""The paper's reward as a TorchRL transform over :class:`~humanoid_rl.envs.HumanoidWalkEnv`.

r = w_I r_I + w_C r_C (eq. 11) with r_I = sum of the weighted imitation terms (eq. 12, Table 1)
and r_C the command term (eq. 13); or the ablation reward r' = 1 while not fallen (eq. 15).
Terms are declared by name; each term's value is written under ``("reward_terms", name)``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import torch
from tensordict import TensorDictBase
from torchrl.data import Composite, Unbounded
from torchrl.envs import Transform

from humanoid_rl.errors import ConfigError

from . import terms as T

__all__ = ["IMITATION_TERMS", "RewardConfig", "WalkReward"]

# name -> (function, robot key, reference key) under "info"
IMITATION_TERMS = {
    "joint_pos": (T.joint_pos_reward, "joint_pos", "ref_joint_pos"),
    "joint_vel": (T.joint_vel_reward, "joint_vel", "ref_joint_vel"),
    "end_effector": (T.end_effector_reward, "ee_pos", "ref_ee_pos"),
    "root_pos": (T.root_pos_reward, "root_pos", "ref_root_pos"),
    "root_vel": (T.root_vel_reward, "root_lin_vel", "ref_root_lin_vel"),
}


@dataclass(frozen=True)
class RewardConfig:
    kind: str  # "paper" (eq. 11) or "alive" (eq. 15)
    w_imitation: float
    w_command: float
    imitation: dict[str, tuple[float, float]]  # name -> (weight, scale)
    command_scale: float

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> RewardConfig:
        known = {"kind", "w_imitation", "w_command", "imitation", "command"}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ConfigError(f"unknown key(s) {unknown} in config section 'reward'; known keys: {sorted(known)}")
        kind = d.get("kind", "paper")
        if kind not in ("paper", "alive"):
            raise ConfigError(f"reward.kind must be 'paper' or 'alive', got {kind!r}")
        terms = dict((d.get("imitation") or {}).get("terms", {}))
        bad = sorted(set(terms) - set(IMITATION_TERMS))
        if bad:
            raise ConfigError(f"reward.imitation.terms: unknown term(s) {bad}; known terms: {sorted(IMITATION_TERMS)}")
        imitation = {}
        for name, spec in terms.items():
            extra = sorted(set(spec) - {"weight", "scale"})
            if extra:
                raise ConfigError(f"reward.imitation.terms.{name}: unknown key(s) {extra}; known: ['scale', 'weight']")
            imitation[name] = (float(spec["weight"]), float(spec["scale"]))
        return cls(
            kind=kind,
            w_imitation=float(d.get("w_imitation", 0.0)),
            w_command=float(d.get("w_command", 0.0)),
            imitation=imitation,
            command_scale=float((d.get("command") or {}).get("scale", 2.0)),
        )


class WalkReward(Transform):
    """Writes ``reward`` (N, 1) and ``("reward_terms", name)`` (N, 1) from the env's ``info``."""

    def __init__(self, cfg: RewardConfig) -> None:
        super().__init__(in_keys=[], out_keys=["reward"])
        self.cfg = cfg
        # zero-weight terms are skipped; resolved once here, not per step
        self._active = [(n, IMITATION_TERMS[n], w, s) for n, (w, s) in cfg.imitation.items() if w != 0.0]
        names = [n for n, *_ in self._active] + (["imitation", "command"] if cfg.kind == "paper" else ["alive"])
        self.term_names = tuple(names)

    def _step(self, tensordict: TensorDictBase, next_tensordict: TensorDictBase) -> TensorDictBase:
        info = next_tensordict["info"]
        values = {}
        if self.cfg.kind == "alive":
            reward = values["alive"] = T.alive_reward(info["fallen"])
        else:
            r_i = torch.zeros(info.batch_size, device=info.device)
            for name, (fn, key, ref_key), weight, scale in self._active:
                values[name] = fn(info[key], info[ref_key], scale=scale)
                r_i = r_i + weight * values[name]
            values["imitation"] = r_i
            values["command"] = T.command_reward(info["base_vel_xy"], info["command"], scale=self.cfg.command_scale)
            reward = self.cfg.w_imitation * r_i + self.cfg.w_command * values["command"]
        reward = torch.where(info["invalid"], torch.zeros_like(reward), reward)
        next_tensordict.set("reward", reward.unsqueeze(-1))
        for name, v in values.items():
            next_tensordict.set(("reward_terms", name), v.unsqueeze(-1))
        return next_tensordict

    def _reset(self, tensordict: TensorDictBase, tensordict_reset: TensorDictBase) -> TensorDictBase:
        zeros = torch.zeros((*tensordict_reset.batch_size, 1), device=tensordict_reset.device)
        for name in self.term_names:
            tensordict_reset.set(("reward_terms", name), zeros.clone())
        return tensordict_reset

    def transform_observation_spec(self, observation_spec: Composite) -> Composite:
        n = observation_spec.shape
        observation_spec["reward_terms"] = Composite(
            {name: Unbounded(shape=(*n, 1), device=observation_spec.device) for name in self.term_names},
            shape=n,
            device=observation_spec.device,
        )
        return observation_spec
