"""Per-job status files of a multirun: failure accounting that does not depend on MLflow.

Every sweep job writes ``railfw-status.json`` into its run directory; the launching process reads
them back when the sweep ends. A job directory without one (the job died) counts as failed; a
launcher that knows a job died before making its directory (:mod:`railfw.app.submitit_launcher`)
writes the status for it.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

__all__ = ["STATUS_FILE", "SWEEP_FAILURES", "record", "failed_jobs"]

STATUS_FILE = "railfw-status.json"
#: "<job name>: <reason>" for every failed job (or sweep step) in this process; the CLI exits non-zero
SWEEP_FAILURES: list[str] = []


def record(output_dir: str | Path, name: str, status: str, error: str | None = None) -> None:
    """Write the job's status (``FINISHED`` or ``FAILED``) atomically into its run directory."""
    path = Path(output_dir) / STATUS_FILE
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps({"name": name, "status": status, "error": error}))
    tmp.replace(path)


def _job_dirs(sweep_dir: Path) -> list[Path]:
    """Folders holding Hydra's ``.hydra`` record of a job, or a job status only."""
    made = {p.parent for p in sweep_dir.rglob(".hydra") if p.is_dir()}
    return sorted(made | {p.parent for p in sweep_dir.rglob(STATUS_FILE) if p.is_file()})


def failed_jobs(sweep_dir: str | Path) -> list[str]:
    """``"<name>: <error>"`` for every job under ``sweep_dir`` that failed or left no status."""
    failed = []
    for job in _job_dirs(Path(sweep_dir)):
        try:
            status = json.loads((job / STATUS_FILE).read_text())
        except (OSError, ValueError):
            failed.append(f"{job.name}: no status (the job died)")
            continue
        if status.get("status") != "FINISHED":
            failed.append(f"{status.get('name') or job.name}: {status.get('error') or status.get('status')}")
    return failed
