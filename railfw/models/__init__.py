"""The built-in plugins: rail models, support laws, wheels, roughness spectra and radiation models.

Each registers in its entry-point group through railfw's ``pyproject.toml``, like a third-party
package; models are thin adapters from parameters to :mod:`railfw.kernels` calls and import no
infrastructure (no I/O, config or tracking library).
"""
