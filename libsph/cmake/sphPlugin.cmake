# sph_add_plugin(<name> SOURCES a.cpp b.cpp ...)
# Builds a plugin library lib<name>.so that a case loads with `libs ("lib<name>.so");` in
# system/controlDict. It links against sph::sph so its models register in libsph's registries.
function(sph_add_plugin name)
    cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
    if(NOT ARG_SOURCES)
        message(FATAL_ERROR "sph_add_plugin(${name}): no SOURCES given")
    endif()
    add_library(${name} MODULE ${ARG_SOURCES})
    set_target_properties(${name} PROPERTIES PREFIX "lib" CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
    target_link_libraries(${name} PRIVATE sph::sph)
endfunction()
