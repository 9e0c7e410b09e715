"""Campaigns: seeded draws, executors (process pool, Dask), the results store and the manifest."""
