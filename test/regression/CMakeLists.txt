# Regression tests: the numbers the project promises (methods.md §3), checked on fresh runs, and
# the errors a user gets for bad input (file, line, valid choices, nearest match).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(expect ${PROJECT_SOURCE_DIR}/test/expectError.sh)
set(cases ${CMAKE_CURRENT_SOURCE_DIR}/cases)

# The paper's 1D tests: dfpm and kgfDsph exact to rounding in all 8 setups, SPH not even C0 at
# the boundary, non-cut FPM/KGF exact away from the jump (checkConsistency1D.py lists them all).
add_test(NAME regression.consistencyTest.discontinuous1D
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/checkConsistency1D.py
                 --app $<TARGET_FILE:consistencyTest>
                 --case ${PROJECT_SOURCE_DIR}/tutorials/consistencyTest/discontinuous1D
                 --work ${CMAKE_CURRENT_BINARY_DIR}/consistencyTest.discontinuous1D)
set_tests_properties(regression.consistencyTest.discontinuous1D PROPERTIES LABELS regression TIMEOUT 120)

# Bad input fails before anything is written, naming the file, the line and the valid choices.
add_test(NAME regression.consistencyTest.unknownDistributionType
         COMMAND ${expect} "Unknown type 'unifrom' in system/consistencyDict line 4, entry 'distributions/uniform/type'; valid: uniform geometric jittered; did you mean 'uniform'"
                 $<TARGET_FILE:consistencyTest> -case ${cases}/unknownDistributionType)
add_test(NAME regression.consistencyTest.unknownMethod
         COMMAND ${expect} "Unknown correction 'fmp' in system/consistencyDict line 12, entry 'methods/fmp/type'; valid: .*fpm.*did you mean 'fpm'"
                 $<TARGET_FILE:consistencyTest> -case ${cases}/unknownMethod)
add_test(NAME regression.consistencyTest.misspeltFunctionKey
         COMMAND ${expect} "Unknown keyword 'leftValeu' in 'functions/piecewiseLinear' in system/consistencyDict line 10; valid: .*leftValue.*did you mean 'leftValue'"
                 $<TARGET_FILE:consistencyTest> -case ${cases}/misspeltFunctionKey)
add_test(NAME regression.consistencyTest.misspeltTopLevelKey
         COMMAND ${expect} "Unknown keyword 'hFactor' in system/consistencyDict line 6; valid: .*hFactors.*did you mean 'hFactors'"
                 $<TARGET_FILE:consistencyTest> -case ${cases}/misspeltTopLevelKey)
# A method named on the command line: the location is the -set.
add_test(NAME regression.consistencyTest.unknownMethodFromSet
         COMMAND ${expect} "Unknown correction 'dfmp' in command line -set system/consistencyDict:methods.*did you mean 'dfpm'"
                 $<TARGET_FILE:consistencyTest> -case ${cases}/unknownMethod
                 -set "system/consistencyDict:methods=(none dfmp)")
set_tests_properties(regression.consistencyTest.unknownDistributionType
    regression.consistencyTest.unknownMethod regression.consistencyTest.misspeltFunctionKey
    regression.consistencyTest.misspeltTopLevelKey regression.consistencyTest.unknownMethodFromSet
    PROPERTIES LABELS regression)

# generateParticles on the dam break at dx 0.02: counts, mass, 0/*.vtp and *.pvd, and an error.
add_test(NAME regression.generateParticles.damBreak2D
         COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:generateParticles> -DCASE=${cases}/generateParticles
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/generateParticles.damBreak2D
                 -DFLUID=1250 -DWALL=918 -DMASS=500
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/checkGenerateParticles.cmake)
set_tests_properties(regression.generateParticles.damBreak2D PROPERTIES LABELS regression TIMEOUT 60)

# A run made to blow up stops cleanly with the guard's message and a readable last state.
add_test(NAME regression.damBreakFoam.guardStopsABlowUp
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/guardStop.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/guardStop)
set_tests_properties(regression.damBreakFoam.guardStopsABlowUp PROPERTIES LABELS regression TIMEOUT 120
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")

# Faults during a run: SIGKILL at random moments (many in the middle of a write) leaves every
# listed output complete, and the run restarts from the latest one.
add_test(NAME regression.damBreakFoam.killDuringWrite
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/killDuringWrite.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/killDuringWrite)
set_tests_properties(regression.damBreakFoam.killDuringWrite PROPERTIES LABELS regression TIMEOUT 300
                     ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")

# dropletSolver: a bad surfaceTension entry fails before any particle is read.
add_test(NAME regression.dropletSolver.unknownSurfaceTension
         COMMAND ${expect} "Unknown surfaceTension 'cfs' in constant/physicalProperties line 7, entry 'surfaceTension/type'; valid: csf.*did you mean 'csf'"
                 $<TARGET_FILE:dropletSolver> -case ${cases}/unknownSurfaceTension)
add_test(NAME regression.dropletSolver.negativeSigma
         COMMAND ${expect} "sigma must be positive.*constant/physicalProperties line 8, entry 'surfaceTension/sigma'"
                 $<TARGET_FILE:dropletSolver> -case ${cases}/negativeSigma)
set_tests_properties(regression.dropletSolver.unknownSurfaceTension regression.dropletSolver.negativeSigma
    PROPERTIES LABELS regression)

# Malformed input (issue: stress tests): seeded mutations of every tutorial dictionary and of the
# generated 0/fluid.vtp; each run must end with exit 0 or libsph's error naming the file, never
# a crash, an unexpected exception or a hang. A bounded number here; more with --mutations.
add_test(NAME regression.fuzzCases
         COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fuzzCases.py
                 --bin ${PROJECT_BINARY_DIR}/bin --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/fuzzCases --mutations 6 --seed 1 --jobs 2
                 --report ${CMAKE_CURRENT_BINARY_DIR}/fuzzCases/report.txt)
set_tests_properties(regression.fuzzCases PROPERTIES LABELS regression TIMEOUT 900)

# sphStability: a small map with stable and guard-stopped runs, and a map of failing runs that
# still completes.
add_test(NAME regression.sphStability.damBreakMap
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stabilityMap.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/stabilityMap)
set_tests_properties(regression.sphStability.damBreakMap PROPERTIES LABELS regression TIMEOUT 300)

# Bad input of this session's keywords: an unknown correction in a stability map (file, line,
# valid choices, nearest match), and a Verlet skin out of range.
add_test(NAME regression.sphStability.unknownCorrection
         COMMAND ${expect} "Unknown correction 'fmp' in system/stabilityDict line 4, entry 'corrections'; valid: .*fpm.*did you mean 'fpm'"
                 $<TARGET_FILE:sphStability> -case ${cases}/stabilityUnknownCorrection)
# (on a generated copy of the tutorial: a clean checkout has no 0/)
add_test(NAME regression.damBreakFoam.skinOutOfRange
         COMMAND bash -c ". '${PROJECT_SOURCE_DIR}/test/copyTutorial.sh' && copyTutorial '${PROJECT_SOURCE_DIR}' tutorials/damBreakFoam/damBreak2D '${CMAKE_CURRENT_BINARY_DIR}/skinOutOfRange' && '$<TARGET_FILE:generateParticles>' -set system/particleDict:dx=0.05 > /dev/null && '${expect}' 'skin must be in \\[0, 2\\] \\(units of h\\) in command line -set system/sphSolution:neighbourSearch/skin' '$<TARGET_FILE:damBreakFoam>' -set system/particleDict:dx=0.05 -set system/sphSolution:neighbourSearch/skin=5")
set_tests_properties(regression.sphStability.unknownCorrection regression.damBreakFoam.skinOutOfRange
    PROPERTIES LABELS regression)
# Built without MPI, -parallel is an error that says how to get it (with MPI: test/mpi).
if(NOT SPH_HAVE_MPI)
    add_test(NAME regression.damBreakFoam.parallelWithoutMpi
             COMMAND bash -c ". '${PROJECT_SOURCE_DIR}/test/copyTutorial.sh' && copyTutorial '${PROJECT_SOURCE_DIR}' tutorials/damBreakFoam/damBreak2D '${CMAKE_CURRENT_BINARY_DIR}/parallelWithoutMpi' && '$<TARGET_FILE:generateParticles>' -set system/particleDict:dx=0.05 > /dev/null && '${expect}' '-parallel: this libsph was built without MPI. Install it \\(etc/installDependencies mpi' '$<TARGET_FILE:damBreakFoam>' -parallel -set system/particleDict:dx=0.05")
    set_tests_properties(regression.damBreakFoam.parallelWithoutMpi PROPERTIES LABELS regression)
endif()

# -threads N on every application (bad values, the log header) and the OpenMP wait policy that
# the applications set by re-executing themselves once; and -threads 1 and -threads 2 writing
# the same bits (a short dam break, every .vtp and .dat compared byte for byte).
add_test(NAME regression.threads.optionAndWaitPolicy
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/threadsOption.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/threadsOption)
add_test(NAME regression.threads.sameBitsOnOneAndTwo
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/threadsIdentical.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/threadsIdentical)
set_tests_properties(regression.threads.optionAndWaitPolicy regression.threads.sameBitsOnOneAndTwo
    PROPERTIES LABELS "regression;threads" TIMEOUT 120)
