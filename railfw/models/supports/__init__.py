"""Built-in support laws, registered in the ``railfw.supports`` entry-point group."""
