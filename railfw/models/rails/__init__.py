"""Built-in rail models, registered in the ``railfw.rails`` entry-point group."""
