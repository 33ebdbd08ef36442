"""Assembly: configuration nodes (``rail``, ``track``, ``vehicle``, ``frequency``) into the problems the solvers
take -- the track and its layout, the wheels, the preload, the random layout, the frequency axis.
"""
