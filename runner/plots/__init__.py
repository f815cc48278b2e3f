"""Seeing a run: the figures of a results folder (``figures``), the robot drawn from its card
(``robot``) and animated through the run (``animation``), and the run's HTML report
(``report``). A results folder is read by ``recording``; the scenario's geometry (planned paths,
obstacles, ground paths) by ``scene``."""
