"""radsph.output"""
