"""Fixtures of the reliability tests: seed decks, small runnable decks, output readers."""

from __future__ import annotations

import pytest

from .corpus import load_seeds, special_files


@pytest.fixture(scope="session")
def seeds(tmp_path_factory):
    return load_seeds(tmp_path_factory.mktemp("seeds"))


@pytest.fixture(scope="session")
def fuzz_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz")
    return folder, special_files(folder / "special")
