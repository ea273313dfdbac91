# Benchmarks: not yet written.
