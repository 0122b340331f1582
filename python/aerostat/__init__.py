"""Python side of the aerostat study runner: a Dask bridge for ``aerostat study run --dask`` and
``python -m aerostat.study``, which runs a study on a Dask cluster (a LocalCluster by default).

Case generation, metrics and the results table live in the Rust ``aerostat`` binary; this package
only moves cases to Dask workers, where a long-lived ``aerostat study serve`` process runs them.
"""

__all__ = ["worker"]
