#!/bin/bash
# Installs libsph into a temporary prefix, builds the myKernel tutorial plugin against that
# install (find_package(sph) from <prefix>/lib/cmake/sph) and loads it with the installed sphInfo.
# Usage: buildAgainstInstall.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cp -r "$source/tutorials/plugins/myKernel" "$work/case"
rm -rf "$work/case/myKernel/build"
libdir=$(ls -d "$work"/prefix/lib*/cmake/sph | head -n 1)
cmake -S "$work/case/myKernel" -B "$work/case/myKernel/build" -DCMAKE_BUILD_TYPE=Release -Dsph_DIR="$libdir" > "$work/cmake.log"
cmake --build "$work/case/myKernel/build" > "$work/build.log"
out=$("$work/prefix/bin/sphInfo" -case "$work/case" -list kernels)
echo "$out"
echo "$out" | grep -q "lucy .*$work/case/myKernel/build/libmyKernel.so" || { echo "plugin not listed from the install tree"; exit 1; }
echo "install tree OK"
