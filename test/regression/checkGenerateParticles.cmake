# checkGenerateParticles.cmake: runs generateParticles on a copy of a case and checks what it
# writes and prints. Usage (CTest):
#   cmake -DAPP=<generateParticles> -DCASE=<case folder> -DWORK=<scratch folder>
#         -DFLUID=<count> -DWALL=<count> -DMASS=<printed total fluid mass> -P checkGenerateParticles.cmake
# Checks: exit code 0; the printed counts and mass; 0/fluid.vtp, 0/wall.vtp, fluid.pvd, wall.pvd
# exist, each .vtp holds its count of points and each .pvd lists its 0/<set>.vtp at time 0; a second run with -set dx=0 fails, naming
# the entry, and leaves the files of the first run in place.
foreach(var APP CASE WORK FLUID WALL MASS)
    if(NOT DEFINED ${var})
        message(FATAL_ERROR "checkGenerateParticles.cmake: -D${var}=... is required")
    endif()
endforeach()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
file(COPY ${CASE}/system ${CASE}/constant DESTINATION ${WORK})

execute_process(COMMAND ${APP} -case ${WORK} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "generateParticles exited with ${rc}")
endif()
foreach(expected "fluid: ${FLUID} particles" "wall: ${WALL} particles" "total mass ${MASS}\n")
    string(FIND "${out}" "${expected}" at)
    if(at EQUAL -1)
        message(FATAL_ERROR "the output does not contain '${expected}'")
    endif()
endforeach()

foreach(set fluid wall)
    foreach(f 0/${set}.vtp ${set}.pvd)
        if(NOT EXISTS ${WORK}/${f})
            message(FATAL_ERROR "generateParticles did not write ${f}")
        endif()
    endforeach()
    file(READ ${WORK}/${set}.pvd pvd)
    if(NOT pvd MATCHES "<DataSet timestep=\"0\"[^>]*file=\"0/${set}.vtp\"")
        message(FATAL_ERROR "${set}.pvd does not list 0/${set}.vtp at time 0:\n${pvd}")
    endif()
    file(READ ${WORK}/0/${set}.vtp vtp LIMIT 4096)
    string(TOUPPER ${set} SET)
    if(NOT vtp MATCHES "<VTKFile[^>]*PolyData.*NumberOfPoints=\"${${SET}}\"")
        message(FATAL_ERROR "0/${set}.vtp is not a VTK PolyData file of ${${SET}} points")
    endif()
endforeach()

execute_process(COMMAND ${APP} -case ${WORK} -set system/particleDict:dx=0
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message("${out}${err}")
if(rc EQUAL 0 OR NOT "${err}" MATCHES "dx must be positive in command line -set system/particleDict:dx")
    message(FATAL_ERROR "dx = 0 did not give the expected error (exit ${rc})")
endif()
if(NOT EXISTS ${WORK}/0/fluid.vtp)
    message(FATAL_ERROR "a failed run removed 0/fluid.vtp")
endif()
