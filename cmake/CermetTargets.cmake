# Compile settings shared by cermet's own (non-deal.II) targets.
add_library(cermet_warnings INTERFACE)
set_target_properties(cermet_warnings PROPERTIES EXPORT_NAME warnings)
target_compile_options(cermet_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                                 -Wno-sign-conversion)

# Hot numeric kernels: -fno-math-errno lets GCC vectorise loops with sqrt (docs/theory/kernel-layout.md).
add_library(cermet_kernel_flags INTERFACE)
set_target_properties(cermet_kernel_flags PROPERTIES EXPORT_NAME kernel_flags)
target_compile_options(cermet_kernel_flags INTERFACE $<$<CONFIG:Release>:-O3 -fno-math-errno>)
if(CERMET_NATIVE)
  target_compile_options(cermet_kernel_flags INTERFACE $<$<CONFIG:Release>:-march=native>)
endif()

# cermet_add_executable(name SOURCES ... LIBS ...): an executable in build/bin.
function(cermet_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} cermet_warnings)
endfunction()
