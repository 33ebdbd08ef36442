"""Built-in wheel models (entry-point group ``railfw.wheels``): ``simple``, ``modal``, ``rigid``.

Each is a :class:`railfw.interfaces.WheelModel` built from ``vehicle.wheel.*``; the contact spring
and the wheels' positions belong to :mod:`railfw.assembly.vehicle`, the attachment law the solvers see to
:mod:`railfw.models.wheels.attachment`.
"""
