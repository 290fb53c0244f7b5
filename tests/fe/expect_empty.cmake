# Fails if DIR holds anything: a failed run must not leave outputs (or a summary) behind.
if(EXISTS ${DIR})
  file(GLOB_RECURSE _left LIST_DIRECTORIES false ${DIR}/*)
  file(GLOB _hidden LIST_DIRECTORIES true ${DIR}/.*)
  if(_left OR _hidden)
    message(FATAL_ERROR "failed runs left files in ${DIR}: ${_left} ${_hidden}")
  endif()
endif()
message(STATUS "${DIR}: nothing left behind")
