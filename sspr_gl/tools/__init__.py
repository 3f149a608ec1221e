"""The tools built on the engine: metrics, bench, tune, hardcases and their reports."""
