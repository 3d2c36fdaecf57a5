"""radsph.deck: Radioss block-format starter and engine decks -> :class:`radsph.model.Model`."""

from radsph.deck.reader import read_deck

__all__ = ["read_deck"]
