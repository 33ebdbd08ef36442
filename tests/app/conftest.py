"""Fixtures shared by the tests of railfw.app (one session-wide store: :mod:`sweep_store`)."""

from sweep_store import sweep_store  # noqa: F401 - the 2 x 2 sweep and plain run, made once per session
