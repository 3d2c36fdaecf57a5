"""radsph.boundaries"""
