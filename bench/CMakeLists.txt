# bench: speed/accuracy benchmarks, never run by ctest
