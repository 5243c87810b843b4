# Google Benchmark targets (not CTest tests: timings are for people, etc/scripts/runBenchmarks
# runs them and writes CSV to benchmarks/).
find_package(benchmark REQUIRED)

add_executable(sphBenchmarkNeighbours neighbourSearchBenchmark.cpp)
target_link_libraries(sphBenchmarkNeighbours PRIVATE sph::sph benchmark::benchmark)
target_compile_options(sphBenchmarkNeighbours PRIVATE -Wall -Wextra)

# Work-precision of the corrections: weight time per particle and gradient errors (counters).
add_executable(sphBenchmarkCorrections correctionsBenchmark.cpp)
target_link_libraries(sphBenchmarkCorrections PRIVATE sph::sph benchmark::benchmark)
target_compile_options(sphBenchmarkCorrections PRIVATE -Wall -Wextra)
