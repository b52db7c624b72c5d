# Benchmarks are scripts (bench_*.py) run against the built binaries; see README.
