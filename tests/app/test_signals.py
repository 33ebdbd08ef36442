"""Signals: SIGTERM raises like SIGINT; interrupts held back through a critical section."""

from __future__ import annotations

import os
import signal

import pytest

from railfw.app.signals import Interrupted, exit_status, interrupts_deferred, interrupts_raise


def test_sigint_during_a_deferred_block_is_raised_after_it():
    done = []
    with pytest.raises(KeyboardInterrupt), interrupts_raise():
        with interrupts_deferred():
            os.kill(os.getpid(), signal.SIGINT)
            done.append("block finished")
        done.append("not reached")
    assert done == ["block finished"]


def test_sigterm_raises_interrupted_with_status_143():
    with pytest.raises(Interrupted) as info, interrupts_raise():
        os.kill(os.getpid(), signal.SIGTERM)  # the handler runs as soon as the call returns
    assert exit_status(info.value) == 143
    assert exit_status(KeyboardInterrupt()) == 130


def test_handlers_are_restored():
    before = signal.getsignal(signal.SIGTERM)
    with interrupts_raise(), interrupts_deferred():
        pass
    assert signal.getsignal(signal.SIGTERM) == before
