# sph_add_application(<name> SOURCES ...): a thin main over libsph, installed to bin/.
function(sph_add_application name)
    cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE sph::sph)
    target_compile_options(${name} PRIVATE -Wall -Wextra)
    install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

add_subdirectory(utilities)
add_subdirectory(consistencyTest)
sph_add_application(damBreakFoam SOURCES damBreakFoam/damBreakFoam.cpp)
sph_add_application(dropletSolver SOURCES dropletSolver/dropletSolver.cpp)
sph_add_application(wcsphFoam SOURCES wcsphFoam/wcsphFoam.cpp)
