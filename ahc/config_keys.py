"""Config mappings as plain dicts, their keys and numbers checked: the part of `ahc.config` that imports
no simulator, so light modules (recorded heave, trackers, config dataclasses) can use it."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from omegaconf import DictConfig, OmegaConf


def to_dict(node: Any) -> dict:
    """A plain, resolved dict from a DictConfig or mapping."""
    if isinstance(node, DictConfig):
        return OmegaConf.to_container(node, resolve=True)
    return dict(node)


def refuse_unknown(values: Mapping, allowed, key: str) -> None:
    """Raise naming ``key``'s unknown keys and the allowed ones."""
    unknown = sorted(set(values) - set(allowed))
    if unknown:
        raise ValueError(f"unknown key(s) {unknown} in '{key}'; allowed: {list(allowed)}")


def is_number(v: Any) -> bool:
    """An int or float config value (a bool, which YAML's true would give, is not one)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def check_count(value: Any, key: str, low: int = 1) -> int:
    """``value`` if it is an integer >= low (a bool is not one); else a ValueError naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise ValueError(f"{key} must be an integer >= {low}, got {value!r}")
    return value


def in_order_of(config: DictConfig, template: DictConfig) -> DictConfig:
    """``config`` with every mapping's keys in ``template``'s order (keys it lacks after them, as they come),
    interpolations kept. A checkpoint stores its config with sorted keys, and the order of a mapping is
    meaning here (a sea state's position seeds its histories, a range's position its share of the draw)."""
    def ordered(value, like):
        if not isinstance(value, dict):
            return value
        like = like if isinstance(like, dict) else {}
        keys = [k for k in like if k in value] + [k for k in value if k not in like]
        return {k: ordered(value[k], like.get(k)) for k in keys}

    return OmegaConf.create(ordered(OmegaConf.to_container(config, resolve=False),
                                    OmegaConf.to_container(template, resolve=False)))
