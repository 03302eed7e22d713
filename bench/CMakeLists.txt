# Benchmarks (Google Benchmark). Speed goals live here, never in tests.
