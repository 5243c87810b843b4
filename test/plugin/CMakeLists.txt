# Plugins built exactly as a user's would be (MODULE libraries through sph_add_plugin) and the
# loader's behaviour with them: found through `libs (...)`, listed with their origin, and
# errors for duplicates, empty plugins and missing files.
include(${PROJECT_SOURCE_DIR}/libsph/cmake/sphPlugin.cmake)
sph_add_plugin(testLucyKernel SOURCES ${PROJECT_SOURCE_DIR}/tutorials/plugins/myKernel/myKernel/MyKernel.cpp)
sph_add_plugin(duplicateKernelPlugin SOURCES duplicatePlugin/DuplicateKernel.cpp)
sph_add_plugin(emptyPlugin SOURCES emptyPlugin/EmptyPlugin.cpp)
add_dependencies(sphUnitTests testLucyKernel duplicateKernelPlugin emptyPlugin)

set(expect ${PROJECT_SOURCE_DIR}/test/expectError.sh)
set(cases ${CMAKE_CURRENT_SOURCE_DIR}/cases)

add_test(NAME plugin.listedWithOriginFromCaseLibs
         COMMAND sphInfo -case ${cases}/lucy -list kernels)
set_tests_properties(plugin.listedWithOriginFromCaseLibs PROPERTIES LABELS plugin
    PASS_REGULAR_EXPRESSION "lucy +Lucy \\(1977\\)[^\n]*libtestLucyKernel\\.so")

add_test(NAME plugin.caseSelectsPluginKernel COMMAND sphInfo -case ${cases}/lucy)
set_tests_properties(plugin.caseSelectsPluginKernel PROPERTIES LABELS plugin
    PASS_REGULAR_EXPRESSION "kernel lucy: support 1 h, hOverDx 2.5.*case OK")

add_test(NAME plugin.fromCommandLine COMMAND sphInfo -libs "(libtestLucyKernel.so)" -list kernels)
set_tests_properties(plugin.fromCommandLine PROPERTIES LABELS plugin PASS_REGULAR_EXPRESSION "lucy")

add_test(NAME plugin.duplicateKeyIsAnError
         COMMAND ${expect} "registers a model twice.*Duplicate kernel 'cubicSpline'.*already registered by libsph"
                 $<TARGET_FILE:sphInfo> -libs libduplicateKernelPlugin.so)
add_test(NAME plugin.emptyPluginIsAnError
         COMMAND ${expect} "Plugin 'libemptyPlugin.so' \\(command line -libs.*registers nothing"
                 $<TARGET_FILE:sphInfo> -libs libemptyPlugin.so)
add_test(NAME plugin.missingPluginListsPathsTried
         COMMAND ${expect} "Cannot load plugin 'libnothere.so'.*tried:.*libnothere.so: no such file"
                 $<TARGET_FILE:sphInfo> -case ${cases}/lucy -libs libnothere.so)
add_test(NAME plugin.misspeltKernelNamesFileLineAndSuggestion
         COMMAND ${expect} "Unknown kernel 'cubicSplne' in system/sphSchemes line 4, entry 'kernel/type'; valid: cubicSpline.*did you mean 'cubicSpline'"
                 $<TARGET_FILE:sphInfo> -case ${cases}/misspeltKernel)
set_tests_properties(plugin.duplicateKeyIsAnError plugin.emptyPluginIsAnError
    plugin.missingPluginListsPathsTried plugin.misspeltKernelNamesFileLineAndSuggestion
    PROPERTIES LABELS plugin)

# The installed package (headers, sphConfig.cmake, sphPlugin.cmake) is enough to build a plugin.
add_test(NAME plugin.buildAgainstInstallTree
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/buildAgainstInstall.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(plugin.buildAgainstInstallTree PROPERTIES LABELS plugin TIMEOUT 300)
