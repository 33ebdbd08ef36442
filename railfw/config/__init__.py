"""Configuration: where the config tree is, override screening (the trust boundary of the command
line), resolution into a plain dict, and whole-config validation.
"""
