# Sourced by the test scripts: copyTutorial SOURCE_DIR TUTORIAL WORK_DIR copies
# SOURCE_DIR/TUTORIAL into a fresh WORK_DIR, changes into it and runs its Allclean (with
# SPH_PROJECT_DIR set), so outputs of a run in the source tree (time directories, a plugin's
# build directory) do not leak into the test.
copyTutorial()
{
    rm -rf "$3" && mkdir -p "$3" && cp -r "$1/$2/." "$3/" && cd "$3" || return 1
    if [ -x ./Allclean ]; then SPH_PROJECT_DIR=$1 ./Allclean > /dev/null 2>&1 || true; fi
}
