# The fuzz harness (fuzz_cli.py): mutated scenes, materials, phase maps, images and command lines
# for the five programs. ctest runs a fast subset (fuzz_quick, a fixed seed); the full run of
# 500 cases per program is the script itself, outside the default test run:
#   tests/fuzz/fuzz_cli.py --bin build/bin --cases 500 --report fuzz.json
if(NOT TARGET cermet-pipeline OR NOT TARGET cermet-fe)
  return()
endif()
add_test(NAME fuzz_quick
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_cli.py
                 --bin ${CMAKE_BINARY_DIR}/bin --cases 14 --seed 1 --timeout 120)
set_tests_properties(fuzz_quick PROPERTIES LABELS "cli;fuzz" TIMEOUT 900)
