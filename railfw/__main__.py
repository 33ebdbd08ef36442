"""``python -m railfw [overrides]``: same as the ``railfw`` command."""

from railfw.app.cli import console_main

console_main()
