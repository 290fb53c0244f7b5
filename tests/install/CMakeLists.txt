# The install: `cmake --install` into a temporary prefix, the prefix moved, then the installed
# programs run from there (their data found relative to themselves), compared with the build
# tree's, and a small project built against the installed CMake package (find_package(cermet)).
# Needs every program built (the install copies them): part of the full build's ctest.
add_test(NAME install_prefix
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_install.py
                 --cmake ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --source ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/work
                 --consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set_tests_properties(install_prefix PROPERTIES LABELS "install;cli" TIMEOUT 600)
