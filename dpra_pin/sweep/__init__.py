"""Design sweeps: designs, their evaluation, execution (local or Dask), table, analysis, plots."""
