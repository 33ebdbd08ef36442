"""Log records held back while a configuration is prepared: shown once it is accepted."""

from __future__ import annotations

import logging
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["held_log_records"]


@contextmanager
def held_log_records() -> Iterator[None]:
    """Hold back the records reaching the root logger's handlers in the block; emit them after it,
    all of them if it succeeds, those above WARNING only if it raises.

    A refused configuration thus reports its one error line, without the warnings (e.g. a rail
    model's frequency range) of a run that will not happen.
    """
    held: list[logging.LogRecord] = []

    class _Hold(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            held.append(record)

    root = logging.getLogger()
    handlers = root.handlers[:]
    root.handlers[:] = [_Hold()]
    ok = False
    try:
        yield
        ok = True
    finally:
        root.handlers[:] = handlers
        for record in held:
            if ok or record.levelno > logging.WARNING:
                for handler in handlers:
                    if record.levelno >= handler.level:
                        handler.handle(record)
