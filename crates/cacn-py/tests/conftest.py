"""Shared fixtures: the repository's example scenarios."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture
def scenarios_dir() -> Path:
    return ROOT / "scenarios"
