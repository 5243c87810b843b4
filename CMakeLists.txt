cmake_minimum_required(VERSION 3.18)
project(libsph VERSION 0.1.0 LANGUAGES CXX)

# libsph: corrected smoothed particle hydrodynamics, laid out like OpenFOAM.
option(SPH_WITH_OPENMP "Build with OpenMP threads" ON)
option(SPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPH_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(SPH_WITH_MPI "Build with MPI, for -parallel runs (libopenmpi-dev), when it is found" ON)
option(SPH_NATIVE "Compile for the building machine's processor (-march=native): wider vectors" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
# Run-time search path so installed applications find libsph.so.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED COMPONENTS program_options)
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOXMLParser)
# muparser reads the formulas of initial fields (sph/core/Expression.hpp); Debian ships no CMake
# package for it, only a pkg-config module.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)
if(SPH_WITH_OPENMP)
    find_package(OpenMP REQUIRED)
endif()
# MPI is optional: without it libsph runs on one process and -parallel says how to enable it.
set(SPH_HAVE_MPI OFF)
if(SPH_WITH_MPI)
    find_package(MPI COMPONENTS CXX)
    if(MPI_CXX_FOUND)
        set(SPH_HAVE_MPI ON)
    else()
        message(STATUS "MPI not found: building without it (etc/installDependencies mpi installs Open MPI)")
    endif()
endif()

# Every executable and library lands in one folder of the build tree, so tutorials find them.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

add_subdirectory(libsph)
add_subdirectory(applications)

if(SPH_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(test)
endif()
