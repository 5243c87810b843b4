# Every tutorial, run as a user would (its Allrun), shortened where it is long, in a copy of the
# case so the source tree stays clean. runTutorial.sh copies the case and runs Allrun there.
function(sph_add_tutorial_test name dir)
    cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;ARGS" ${ARGN})
    if(NOT ARG_TIMEOUT)
        set(ARG_TIMEOUT 600)
    endif()
    add_test(NAME tutorial.${name}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/runTutorial.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
                     ${dir} ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARG_ARGS})
    # ctest -j runs two of these at once on a 2-core machine: one thread each, waiting passively,
    # instead of four threads spinning at every barrier while their partner is descheduled
    # (measured: the shortened damBreakPressure2D, 18 s alone, took over 600 s that way).
    set_tests_properties(tutorial.${name} PROPERTIES LABELS "tutorial;${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                         ENVIRONMENT "OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive")
endfunction()

sph_add_tutorial_test(plugins.myKernel tutorials/plugins/myKernel)
sph_add_tutorial_test(plugins.myCorrection tutorials/plugins/myCorrection)

# The consistency tests of the corrections (methods.md §3), figures included (needs matplotlib).
sph_add_tutorial_test(consistencyTest.discontinuous1D tutorials/consistencyTest/discontinuous1D TIMEOUT 120)
sph_add_tutorial_test(consistencyTest.disordered2D tutorials/consistencyTest/disordered2D TIMEOUT 120)

# The paper's dam break, shortened (dx 0.02 to t = 0.6 s, T = 3.8): the surge front must stay
# within 10% of Martin & Moyce (1952) on average (etc/scripts/frontError.py).
sph_add_tutorial_test(damBreakFoam.damBreak2D tutorials/damBreakFoam/damBreak2D TIMEOUT 900
    ARGS -set system/controlDict:endTime=0.6 -set system/particleDict:dx=0.02)
add_test(NAME regression.damBreakFoam.frontAgainstMartinMoyce
         COMMAND ${PROJECT_SOURCE_DIR}/etc/scripts/frontError.py
                 ${CMAKE_CURRENT_BINARY_DIR}/damBreakFoam.damBreak2D/postProcessing/surgeFront/0/surgeFront.dat --max 0.10)
set_tests_properties(regression.damBreakFoam.frontAgainstMartinMoyce PROPERTIES LABELS regression
    DEPENDS tutorial.damBreakFoam.damBreak2D FIXTURES_REQUIRED damBreak2D)
set_tests_properties(tutorial.damBreakFoam.damBreak2D PROPERTIES FIXTURES_SETUP damBreak2D)

# The square droplet, coarse (dx 1/20 mm, 400 particles) and short (10 ms, about 8 periods of
# the n = 4 mode): it rounds (radiusMax - radiusMin falls below half its start, and below 6% of
# R; measured 2.5%), no particle escapes (radiusMax < 1.5 R), the kinetic energy decays below 2%
# of its peak (0.7%) and the mean curvature is within 5% of 1/R (-3.9%; the default dx 1/40 mm
# gives -1.3% at 50 ms).
sph_add_tutorial_test(dropletSolver.squareDroplet tutorials/dropletSolver/squareDroplet TIMEOUT 300
    ARGS -set system/particleDict:dx=5e-5 -set system/controlDict:endTime=0.01)
add_test(NAME regression.dropletSolver.squareDropletRounds
         COMMAND ${PROJECT_SOURCE_DIR}/etc/scripts/dropletCheck.py
                 ${CMAKE_CURRENT_BINARY_DIR}/dropletSolver.squareDroplet/postProcessing/dropletShape/0/dropletShape.dat
                 --sigma 0.072 --rounds --max-radius-ratio 1.5 --max-energy-ratio 0.02
                 --max-roundness 0.06 --max-curvature-error 0.05)
set_tests_properties(regression.dropletSolver.squareDropletRounds PROPERTIES LABELS regression
    DEPENDS tutorial.dropletSolver.squareDroplet FIXTURES_REQUIRED squareDroplet)
set_tests_properties(tutorial.dropletSolver.squareDroplet PROPERTIES FIXTURES_SETUP squareDroplet)

# The wall-pressure dam break (Buchner 2002), coarse (dx 0.02 = H/30) and short (t = 0.9 s,
# T = 3.6): the fully corrected default scheme (kgf, reverse form, shifting, Riemann dissipation)
# runs through the impact, which arrives within 3% of the experiment's T (P first above 0.3;
# measured +2.3%).
sph_add_tutorial_test(damBreakFoam.damBreakPressure2D tutorials/damBreakFoam/damBreakPressure2D TIMEOUT 600
    ARGS -set system/controlDict:endTime=0.9 -set system/particleDict:dx=0.02)
add_test(NAME regression.damBreakFoam.impactAgainstBuchner
         COMMAND ${PROJECT_SOURCE_DIR}/etc/scripts/buchnerPressure.py
                 ${CMAKE_CURRENT_BINARY_DIR}/damBreakFoam.damBreakPressure2D/postProcessing/wallPressure/0/wallPressure.dat
                 --maxImpactError 0.03)
set_tests_properties(regression.damBreakFoam.impactAgainstBuchner PROPERTIES LABELS regression
    DEPENDS tutorial.damBreakFoam.damBreakPressure2D FIXTURES_REQUIRED damBreakPressure2D)
set_tests_properties(tutorial.damBreakFoam.damBreakPressure2D PROPERTIES FIXTURES_SETUP damBreakPressure2D)

# The Taylor-Green vortex (Re 100, t = 1) at the tutorial's dx = 1/50 and at 1/25, with the
# default scheme (kernelGradientCorrection in all terms and the viscosity, reverse form, shifting): the
# kinetic energy decays at the exact rate 16 pi^2 nu within 2% (measured -0.4%), the L2 velocity
# error at 1/50 is below 1% (0.47%) and falls from 1/25 to 1/50 at an order of at least 1.5
# (4.1; 1/50 -> 1/100 is 2.4, see doc/validation.md).
sph_add_tutorial_test(wcsphFoam.taylorGreen2D tutorials/wcsphFoam/taylorGreen2D TIMEOUT 600)
sph_add_tutorial_test(wcsphFoam.taylorGreen2D.coarse tutorials/wcsphFoam/taylorGreen2D TIMEOUT 300
    ARGS -set system/particleDict:dx=0.04)
add_test(NAME regression.wcsphFoam.taylorGreenDecayAndOrder
         COMMAND ${PROJECT_SOURCE_DIR}/etc/scripts/taylorGreen.py
                 ${CMAKE_CURRENT_BINARY_DIR}/wcsphFoam.taylorGreen2D.coarse/postProcessing/taylorGreen/0/taylorGreen.dat
                 --compare ${CMAKE_CURRENT_BINARY_DIR}/wcsphFoam.taylorGreen2D/postProcessing/taylorGreen/0/taylorGreen.dat
                 --minOrder 1.5)
add_test(NAME regression.wcsphFoam.taylorGreenDecayRate
         COMMAND ${PROJECT_SOURCE_DIR}/etc/scripts/taylorGreen.py
                 ${CMAKE_CURRENT_BINARY_DIR}/wcsphFoam.taylorGreen2D/postProcessing/taylorGreen/0/taylorGreen.dat
                 --decayTolerance 0.02 --maxL2 0.01)
set_tests_properties(regression.wcsphFoam.taylorGreenDecayAndOrder regression.wcsphFoam.taylorGreenDecayRate
    PROPERTIES LABELS regression DEPENDS "tutorial.wcsphFoam.taylorGreen2D;tutorial.wcsphFoam.taylorGreen2D.coarse"
    FIXTURES_REQUIRED taylorGreen2D)
set_tests_properties(tutorial.wcsphFoam.taylorGreen2D tutorial.wcsphFoam.taylorGreen2D.coarse
    PROPERTIES FIXTURES_SETUP taylorGreen2D)

# ---- hydrostaticTank (a water column at rest; hydrostaticError function object) --------------
# The tutorial's own resolution (dx H/25), shortened to 2 s (its 10 s take 1-2 minutes): the max
# of |p - rho0 g (H - y)| / (rho0 g H) below the free-surface band stays within 1% in every row
# (measured 0.90%, at t = 0.5 s) and the run reaches 2 s (etc/scripts/hydrostaticError.py).
sph_add_tutorial_test(damBreakFoam.hydrostaticTank tutorials/damBreakFoam/hydrostaticTank TIMEOUT 300
    ARGS -set system/controlDict:endTime=2)
add_test(NAME regression.damBreakFoam.hydrostaticTankError
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/etc/scripts/hydrostaticError.py
                 ${CMAKE_CURRENT_BINARY_DIR}/damBreakFoam.hydrostaticTank/postProcessing/hydrostaticError/0/hydrostaticError.dat
                 --endTime 2 --max 0.01)
set_tests_properties(regression.damBreakFoam.hydrostaticTankError PROPERTIES LABELS regression
    DEPENDS tutorial.damBreakFoam.hydrostaticTank FIXTURES_REQUIRED hydrostaticTank)
set_tests_properties(tutorial.damBreakFoam.hydrostaticTank PROPERTIES FIXTURES_SETUP hydrostaticTank)

# SPHERIC benchmark test 2 (the 3D dam break with a box obstacle, 205,000 particles at the
# tutorial's dx 0.02), shortened to its first 0.05 s: generation (obstacle, closed tank), the 3D
# run with one-sided probes on the obstacle's face (dry until the surge arrives at t = 0.4 s) and
# the comparison script. The full run (to T = 5.3) is the tutorial's Allrun (doc/validation.md).
sph_add_tutorial_test(damBreakFoam.damBreakObstacle3D tutorials/damBreakFoam/damBreakObstacle3D TIMEOUT 600
    ARGS -set system/controlDict:endTime=0.05)
