"""Versions of the software that produced a recording, so a playback can say what made it."""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from importlib import metadata


@cache
def _installed_versions() -> tuple[tuple[str, str], ...]:
    """Looked up once per process: importlib.metadata scans site-packages (milliseconds)."""
    versions: dict[str, str] = {}
    for package in ("redcrl-jsbsim", "jsbsim", "numpy", "gymnasium"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = "unknown"
    return tuple(versions.items())


def software_versions() -> dict[str, str]:
    return dict(_installed_versions())


def describe_software(versions: Mapping[str, str]) -> str:
    """e.g. 'redcrl-jsbsim 0.1.0 (JSBSim 1.3.3)'."""
    return f"redcrl-jsbsim {versions.get('redcrl-jsbsim', 'unknown')} (JSBSim {versions.get('jsbsim', 'unknown')})"
