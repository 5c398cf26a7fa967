"""Timings: the control cycle against the paper's Table 1, and sweep throughput."""
