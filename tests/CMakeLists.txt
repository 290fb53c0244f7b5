# tests/ — GoogleTest suites per module and ctest cross-validation between modules.
include(GoogleTest)

# cermet_add_gtest(name SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [ENVIRONMENT VAR=value ...])
function(cermet_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main cermet_warnings)
  target_compile_definitions(${name} PRIVATE CERMET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                                             CERMET_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  string(REPLACE ";" "," _labels "${ARG_LABELS}")
  set(_env "")
  if(ARG_ENVIRONMENT)
    set(_env ENVIRONMENT "${ARG_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${_labels}" TIMEOUT ${ARG_TIMEOUT} ${_env}
                       DISCOVERY_TIMEOUT 60)
endfunction()

# cermet_add_cli_test(name COMMAND ... [EXPECT_EXIT code] [WILL_FAIL]) — end-to-end runs of the
# executables; EXPECT_EXIT checks the exit code through a tiny wrapper script.
function(cermet_add_cli_test name)
  cmake_parse_arguments(ARG "" "EXPECT_EXIT;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT DEFINED ARG_EXPECT_EXIT)
    set(ARG_EXPECT_EXIT 0)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  # Escaped semicolons keep the whole command in the one -DCMD argument (unescaped, add_test would
  # hand the program's arguments to cmake itself and run the program without them).
  string(REPLACE ";" "\\;" _cmd "${ARG_COMMAND}")
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DEXPECT=${ARG_EXPECT_EXIT} "-DCMD=${_cmd}"
                   -P ${PROJECT_SOURCE_DIR}/tests/expect_exit.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS "cli;${ARG_LABELS}")
endfunction()

foreach(part mixture structure mca fe compare cross study robustness fuzz docs install report)
  if(part IN_LIST CERMET_SKIP_PARTS)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
