"""radsph.boundaries.inout"""
