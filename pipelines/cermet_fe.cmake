# cermet-fe: the deal.II verification (fe_verify/) behind the common CLI.
if(TARGET cermet_fe)
  cermet_add_executable(cermet-fe
    SOURCES ${CMAKE_CURRENT_LIST_DIR}/cermet_fe.cpp
    LIBS cermet_fe cermet_cli MPI::MPI_CXX)
endif()
