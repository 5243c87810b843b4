# libsph: one shared library (a static one would drop self-registrations and give plugins a
# second registry). Each model is a .hpp/.cpp pair under src/<family>/; they are globbed so that
# adding a model is adding a file pair.
file(GLOB_RECURSE SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sph SHARED ${SPH_SOURCES})
add_library(sph::sph ALIAS sph)
set_target_properties(sph PROPERTIES
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
    EXPORT_NAME sph)

include(GenerateExportHeader)
generate_export_header(sph EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/include/sph/core/Export.hpp)

set(SPH_PLUGIN_INSTALL_DIR "${CMAKE_INSTALL_FULL_LIBDIR}/sph/plugins")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/BuildInfo.hpp.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/sph/core/BuildInfo.hpp @ONLY)

target_include_directories(sph
    PUBLIC
        $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
        $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(sph PUBLIC cxx_std_17)
target_link_libraries(sph PUBLIC Eigen3::Eigen ${CMAKE_DL_LIBS}
                          PRIVATE Boost::program_options)
# VTK stays private: its headers appear only in src/io/.
target_link_libraries(sph PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOXMLParser)
# muparser stays private too: its headers appear only in src/core/Expression.cpp (a pimpl).
target_link_libraries(sph PRIVATE PkgConfig::MUPARSER)
if(SPH_WITH_OPENMP)
    target_link_libraries(sph PUBLIC OpenMP::OpenMP_CXX)
endif()
# MPI stays private: mpi.h appears only in src/parallel/Communicator.cpp.
if(SPH_HAVE_MPI)
    target_link_libraries(sph PRIVATE MPI::MPI_CXX)
    target_compile_definitions(sph PRIVATE SPH_HAVE_MPI=1)
endif()
target_compile_options(sph PRIVATE -Wall -Wextra)
# No errno from the maths functions (libsph never reads it): std::sqrt then compiles to the
# instruction alone, without a branch to the library call for negative arguments, and loops of
# square roots vectorise. Results are the same to the bit (sqrt is correctly rounded either way).
target_compile_options(sph PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)
# No floating-point traps (libsph never enables or tests the exception flags): the compiler may
# then evaluate both sides of a select, so loops with one, such as the kernels' batched
# evaluation of their piecewise shapes, vectorise. Results are the same to the bit.
target_compile_options(sph PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-trapping-math>)
# SPH_NATIVE: the instructions of the building machine's processor (AVX2 and FMA where it has
# them; 10% more particle-steps a second in the 3D tank, doc/performance.md). Public, so that
# whatever links libsph (the applications, tests, plugins through find_package) sees Eigen's
# types with the same alignment. No fused multiply-adds: every pass that forms the same expression
# gets the same bits (stored and recomputed pair data agree to the bit), as without the option;
# the binaries run only on processors with the same instructions.
if(SPH_NATIVE)
    include(CheckCXXCompilerFlag)
    check_cxx_compiler_flag(-march=native SPH_COMPILER_HAS_MARCH_NATIVE)
    if(SPH_COMPILER_HAS_MARCH_NATIVE)
        # (Without AVX-512: GCC 12's headers warn through Eigen's AVX-512 kernels.)
        target_compile_options(sph PUBLIC -march=native -mno-avx512f -ffp-contract=off)
    else()
        message(STATUS "SPH_NATIVE: the compiler does not take -march=native; building for the generic processor")
    endif()
endif()

# ---- install and export: find_package(sph) for out-of-tree plugins -------------------------
include(CMakePackageConfigHelpers)
install(TARGETS sph EXPORT sphTargets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/sph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/include/sph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sphTargets NAMESPACE sph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
configure_package_config_file(cmake/sphConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake
    INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
    COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sphConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
              cmake/sphPlugin.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sph)

# The build tree is a package too, so a plugin can be built against it without installing.
export(EXPORT sphTargets NAMESPACE sph:: FILE ${PROJECT_BINARY_DIR}/sphTargets.cmake)
file(WRITE ${PROJECT_BINARY_DIR}/sphConfig.cmake
"include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(OpenMP)
include(\${CMAKE_CURRENT_LIST_DIR}/sphTargets.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/sphPlugin.cmake)
")
configure_file(${CMAKE_CURRENT_BINARY_DIR}/sphConfigVersion.cmake
               ${PROJECT_BINARY_DIR}/sphConfigVersion.cmake COPYONLY)
