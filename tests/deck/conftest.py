"""Fixtures of the deck tests: the bundled decks, read once per session."""

import os

import pytest

from radsph.deck import read_deck

DECKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "decks")


@pytest.fixture(scope="session")
def allkw():
    return read_deck(os.path.join(DECKS, "all_keywords_0000.rad"))


@pytest.fixture(scope="session")
def channel():
    return read_deck(os.path.join(DECKS, "channel_0000.rad"))
