"""Parallel maps over the machine's cores (joblib, :mod:`~railfw.parallel.sweep`), the one rule that
plans them (:mod:`~railfw.parallel.policy`) and the process set-up they need (:mod:`~railfw.parallel.allocator`).
"""
