"""Tools around the engine, not part of it: benchmarks (bench, floor, counting), the
allocator setting of the command line, and the CPython/Pyodide cross-check workload."""
