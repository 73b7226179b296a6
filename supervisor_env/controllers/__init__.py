"""Supervisor controllers of the bundled worlds: the programs ``zenbots run`` starts."""
