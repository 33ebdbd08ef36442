"""railfw's subclasses of the submitit plugin's launchers, declared here because Hydra instantiates
launchers only from the ``hydra_plugins`` package; what they do is
:class:`railfw.app.submitit_launcher.RailfwSubmitit`. ``railfw -m hydra/launcher=submitit_slurm``
(or ``submitit_local``) runs them (:class:`railfw.app.hydra_callbacks.SweepCallback`). Without the
extra ``railfw[slurm]`` (hydra-submitit-launcher) this module defines nothing."""

from __future__ import annotations

try:
    from hydra_plugins.hydra_submitit_launcher import submitit_launcher as _plugin
except ImportError:  # hydra-submitit-launcher is not installed
    _plugin = None

__all__ = ["LocalLauncher", "SlurmLauncher"] if _plugin is not None else []

if _plugin is not None:
    from railfw.app.submitit_launcher import RailfwSubmitit

    class LocalLauncher(RailfwSubmitit, _plugin.LocalLauncher):
        """``hydra/launcher=submitit_local``: every job in its own process on this machine."""

    class SlurmLauncher(RailfwSubmitit, _plugin.SlurmLauncher):
        """``hydra/launcher=submitit_slurm``: the jobs as one Slurm job array."""
