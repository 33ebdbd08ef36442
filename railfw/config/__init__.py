"""Configuration checks: whole-config validation, override screening (the trust boundary of the command
line) and the command line's precheck.
"""
