"""radsph.physics"""
