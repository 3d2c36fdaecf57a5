"""radsph.deck"""
