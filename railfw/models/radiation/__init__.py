"""Built-in radiation models, registered in the ``railfw.radiation`` entry-point group.

``cylinder`` (rail: 2-D radiation of a vibrating cylinder of equivalent radius), ``sleeper_piston``
(sleepers: baffled rectangular piston, eq. 8.7-8.8, with low-frequency grouping) and ``tabulated``
(rail or sleepers: sound power for unit velocity from config lists or a CSV file). Normalisation:
:class:`railfw.interfaces.RadiationModel`; theory: docs/theory/noise.md#3-radiation-normalisation.
"""
