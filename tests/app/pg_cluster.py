"""A throw-away PostgreSQL cluster on 127.0.0.1 (``initdb``, ``pg_ctl``), for the backend-store test.

PostgreSQL refuses to run as root: as root the cluster belongs to, and runs as, the unprivileged
user ``nobody``. Where the binaries, that user or psycopg2 are missing, :func:`postgres_cluster`
skips the test saying why (``.ci/run`` installs Debian's ``postgresql`` and the extra ``server``).
"""

from __future__ import annotations

import glob
import os
import pwd
import shutil
import subprocess
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from mlflow_server import free_port

__all__ = ["postgres_bin", "postgres_cluster"]


def postgres_bin() -> Path | None:
    """The folder of ``initdb`` and ``pg_ctl``: on PATH, else Debian's newest /usr/lib/postgresql/*/bin."""
    found = shutil.which("initdb")
    if found and shutil.which("pg_ctl"):
        return Path(found).resolve().parent
    debian = sorted(glob.glob("/usr/lib/postgresql/*/bin/initdb"),
                    key=lambda path: int(Path(path).parts[-3]) if Path(path).parts[-3].isdigit() else 0)
    return Path(debian[-1]).parent if debian else None


def _owner() -> dict[str, int]:
    """``subprocess`` arguments that run the cluster as ``nobody`` when this process is root, else {}."""
    if os.geteuid() != 0:
        return {}
    try:
        nobody = pwd.getpwnam("nobody")
    except KeyError:
        pytest.skip("PostgreSQL refuses to run as root and this machine has no user 'nobody' to run it as")
    return {"user": nobody.pw_uid, "group": nobody.pw_gid, "extra_groups": []}


@contextmanager
def postgres_cluster() -> Iterator[tuple[str, str]]:
    """A fresh cluster with a database ``mlflow`` (user ``mlflow``, trust authentication, only on
    127.0.0.1 and a socket in its own folder); yield its SQLAlchemy URI (driver psycopg2) and the
    server's version;
    stop it (immediate shutdown) and remove it afterwards, also on failure."""
    psycopg2 = pytest.importorskip("psycopg2", reason="psycopg2 is not installed (pip install 'railfw[server]')")
    binaries = postgres_bin()
    if binaries is None:
        pytest.skip("PostgreSQL's initdb/pg_ctl are not installed (.ci/run: apt-get install postgresql)")
    owner = _owner()
    root = Path(tempfile.mkdtemp(prefix="railfw-pg-"))  # under /tmp: reachable by the unprivileged owner
    data, port = root / "data", free_port()
    if owner:
        os.chown(root, owner["user"], owner["group"])
    env = {k: v for k, v in os.environ.items() if not k.startswith("PG")}
    run = {"cwd": root, "env": env, "capture_output": True, "text": True, "timeout": 120, **owner}
    started = False
    try:
        made = subprocess.run([str(binaries / "initdb"), "-D", str(data), "-U", "mlflow", "--auth=trust", "-E", "UTF8",
                               "--no-sync"], **run, check=False)
        if made.returncode != 0:
            pytest.fail(f"initdb failed: {made.stderr[-2000:]}")
        options = f"-c listen_addresses=127.0.0.1 -p {port} -k {root} -c fsync=off -c max_connections=50"
        start = subprocess.run([str(binaries / "pg_ctl"), "-D", str(data), "-l", str(root / "postgres.log"), "-w",
                                "-t", "60", "-o", options, "start"], **run, check=False)
        started = start.returncode == 0
        if not started:
            pytest.fail(f"pg_ctl start failed: {start.stderr[-1000:]} {(root / 'postgres.log').read_text()[-2000:]}")
        connection = psycopg2.connect(host="127.0.0.1", port=port, user="mlflow", dbname="postgres")
        try:
            connection.autocommit = True
            with connection.cursor() as cursor:
                cursor.execute("CREATE DATABASE mlflow")
                cursor.execute("SHOW server_version")
                version = cursor.fetchone()[0]
        finally:
            connection.close()
        yield f"postgresql+psycopg2://mlflow@127.0.0.1:{port}/mlflow", version
    finally:
        if started:
            subprocess.run([str(binaries / "pg_ctl"), "-D", str(data), "-m", "immediate", "-w", "stop"], **run,
                           check=False)
        shutil.rmtree(root, ignore_errors=True)
