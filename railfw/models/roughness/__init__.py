"""Built-in roughness spectra, registered in the ``railfw.roughness`` entry-point group.

``tabulated`` (config lists or a CSV file), ``iso3095_limit`` (ISO 3095 rail roughness limit),
``cnossos_wheel`` and ``cnossos_rail`` (CNOSSOS-EU tables); :mod:`railfw.models.roughness.combined`
combines a wheel and a rail spectrum, maps them to frequency bands for a train speed and applies
the optional contact filter. Theory: docs/theory/noise.md#1-roughness.
"""
