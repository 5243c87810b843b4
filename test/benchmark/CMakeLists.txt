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

# The thread-scaling tools (etc/scripts/benchmarkDamBreak.py, etc/scripts/ompRegionTimes.py):
# the machine's own 1 -> N thread capacity, and per-region OpenMP timing preloaded into a run.
# Both are about threads, so they exist only in an OpenMP build (OpenMP found at the top level).
if(SPH_WITH_OPENMP)
    add_executable(sphThreadCapacity threadCapacity.cpp)
    target_link_libraries(sphThreadCapacity PRIVATE OpenMP::OpenMP_CXX)
    target_compile_options(sphThreadCapacity PRIVATE -Wall -Wextra)

    add_library(sphOmpRegionTimes MODULE ompRegionTimes.cpp)
    target_link_libraries(sphOmpRegionTimes PRIVATE OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
    target_compile_options(sphOmpRegionTimes PRIVATE -Wall -Wextra)
endif()
