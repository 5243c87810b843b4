# Tests of the MPI layer, run under mpirun on 2 and 3 processes (oversubscribed: the CI machine
# has 2 cores). Only with MPI (SPH_HAVE_MPI).
if(NOT MPIEXEC_EXECUTABLE)
    message(STATUS "mpiexec not found (openmpi-bin): the MPI tests are not added")
    return()
endif()
add_executable(sphMpiTests testMpiMain.cpp testMpiDecomposition.cpp testMpiParallelIO.cpp
                           testMpiHalo.cpp testMpiMigration.cpp testMpiDistributedStep.cpp
                           testMpiRunOutput.cpp)
target_link_libraries(sphMpiTests PRIVATE sph::sph GTest::gtest
                      VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOXMLParser)
foreach(np 2 3)
    add_test(NAME mpi.np${np}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${np} --oversubscribe ${MPIEXEC_PREFLAGS}
                     $<TARGET_FILE:sphMpiTests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi.np${np} PROPERTIES LABELS mpi TIMEOUT 120 RUN_SERIAL TRUE
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# damBreakFoam -parallel on 1, 2 and 3 processes, restarted on another count: the function-object
# files match the one-process run; an error on one process ends them all. Every MPI test runs
# alone (RUN_SERIAL): their waiting processes spin, and two jobs at once oversubscribe the cores.
add_test(NAME mpi.damBreakFoamParallel
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/parallelRun.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/parallelRun ${MPIEXEC_EXECUTABLE})
set_tests_properties(mpi.damBreakFoamParallel PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL TRUE)
