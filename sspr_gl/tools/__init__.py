"""The tools built on the engine: metrics, bench, tune, hardcases, gaps and their reports."""
