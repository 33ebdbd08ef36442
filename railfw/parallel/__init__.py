"""Parallel maps over the machine's cores (joblib) and the process set-up they need.
"""
