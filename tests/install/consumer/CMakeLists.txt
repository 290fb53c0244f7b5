# A code outside cermet that uses its installed package: reads the installed NiCr material through
# cermet::mixture and prints two of its values (tests/install/test_install.py).
cmake_minimum_required(VERSION 3.25)
project(cermet_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(cermet 0.1 REQUIRED)
add_executable(read_material read_material.cpp)
target_link_libraries(read_material PRIVATE cermet::mixture)
target_compile_definitions(read_material PRIVATE CERMET_DATA="${cermet_DATA_DIR}")
