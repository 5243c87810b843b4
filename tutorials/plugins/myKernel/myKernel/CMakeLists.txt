# A libsph plugin, built out of tree against an installed libsph (or its build tree):
#   cmake -S . -B build -Dsph_DIR=<libsph build or <prefix>/lib/cmake/sph> && cmake --build build
cmake_minimum_required(VERSION 3.18)
project(myKernel LANGUAGES CXX)
find_package(sph REQUIRED)
sph_add_plugin(myKernel SOURCES MyKernel.cpp)
