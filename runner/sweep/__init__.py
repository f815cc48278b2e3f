"""Sweeps and Monte Carlo studies of full scenarios, run on Dask (``triflap sweep``).

``sweepfile`` reads and validates a sweep file, ``points`` expands it into points (a grid, or
seeded random samples, times the seeds) and builds each point's resolved scenario on the
client, ``shipping`` packs a scenario with the files its parameters name so that a worker on
another machine needs nothing but triflap, ``execute`` runs the points on a Dask cluster with a
per-point timeout, and ``table`` writes ``points.csv`` as the points finish, the Parquet copy
and ``summary.json``.
"""
