"""Start a forked helper process that serves requests over a pair of pipes (plot and tracking workers)."""

from __future__ import annotations

import os
from collections.abc import Callable

__all__ = ["fork_server"]


def fork_server(serve: Callable[..., None], *args: object) -> tuple[int, int, int] | None:
    """Fork a child that runs ``serve(request_read, reply_write, *args)`` and must leave via ``os._exit``.

    Returns ``(pid, request_write, reply_read)`` for the parent, or None where ``os.fork`` is missing.
    Each side closes the pipe ends it does not use.
    """
    if not hasattr(os, "fork"):
        return None
    request_read, request_write = os.pipe()
    reply_read, reply_write = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - runs in the child, which leaves through os._exit
        os.close(request_write)
        os.close(reply_read)
        serve(request_read, reply_write, *args)
    os.close(request_read)
    os.close(reply_write)
    return pid, request_write, reply_read
