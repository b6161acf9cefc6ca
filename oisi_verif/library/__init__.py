"""Generic units (sources, gains, oscillators) for examples, tests and benchmarks."""
