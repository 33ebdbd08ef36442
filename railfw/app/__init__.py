"""The application: the ``railfw`` command line, MLflow tracking, the forked worker helpers, Hydra callbacks
and the report printers. The top layer: it imports every layer below it and nothing imports it.
"""
