# myCorrection: the `ridgeFpm` correction (MyCorrection.hpp) as a libsph plugin, built out of tree
# against an installed libsph or its build tree (both are CMake packages):
#   cmake -S . -B build -Dsph_DIR=<libsph build or <prefix>/lib/cmake/sph> && cmake --build build
# A case loads the result with `libs ("myCorrection/build/libmyCorrection.so");` in controlDict.
cmake_minimum_required(VERSION 3.18)
project(myCorrection LANGUAGES CXX)
find_package(sph REQUIRED)
sph_add_plugin(myCorrection SOURCES MyCorrection.cpp)
