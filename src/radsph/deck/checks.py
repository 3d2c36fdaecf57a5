"""Whole-model checks once every keyword is read (cross references, beyond-Radioss checks)."""

from __future__ import annotations

from radsph.deck.builder import Builder


def run_all(b: Builder) -> None:
    pass
