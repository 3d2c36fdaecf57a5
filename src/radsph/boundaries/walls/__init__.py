"""radsph.boundaries.walls"""
