"""Reading the package's YAML files (parameters, obstacle sets, the thesis's tests) with errors that
name the file. ROS-free."""
from __future__ import annotations

import os
from typing import Mapping, Type

import yaml


def read_mapping(path: str, error: Type[Exception], what: str) -> dict:
    """The mapping in the YAML file ``path``; ``error(message)`` names the file when it is missing,
    malformed or not a mapping (``what`` says which file it should have been)."""
    if not os.path.isfile(path):
        raise error(f"{what} not found: {path}")
    try:
        with open(path) as f:
            data = yaml.safe_load(f) or {}
    except yaml.YAMLError as exc:
        raise error(f"{path}: malformed YAML: {exc}") from None
    if not isinstance(data, Mapping):
        raise error(f"{path}: expected a mapping at the top level of this {what}")
    return dict(data)
