cermet_add_gtest(test_mixture
  SOURCES test_parameters.cpp test_material.cpp test_mixing.cpp test_transition_profile.cpp
          test_pair_strength.cpp test_j2_return.cpp test_phase_map_hdf5.cpp test_hdf5_file.cpp
          test_canvas.cpp
          test_interface_gradient.cpp
  LIBS cermet_mixture PNG::PNG cermet::hdf5
  LABELS unit mixture)
