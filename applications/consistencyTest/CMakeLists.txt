# consistencyTest: the consistency tests of the particle approximations (methods.md §2-3).
sph_add_application(consistencyTest
    SOURCES consistencyTest.cpp Distributions.cpp TestFunctions.cpp)
