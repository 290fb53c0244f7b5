#pragma once
// The materials of the tests, read from the repository's own material files (data/materials/*.ini),
// so that a test of "NiCr" or "TiC" uses the values the program uses and a changed material file
// changes the tests with it.
#include <filesystem>
#include <string>

#include "cermet/mixture/material.hpp"

namespace cermet::test_materials {

/// data/materials/<name>.ini (CERMET_TEST_DATA_DIR is the repository's data folder).
inline mixture::Material from_data(const std::string& name) {
  return mixture::read_material(std::filesystem::path(CERMET_TEST_DATA_DIR) / "materials" /
                                (name + ".ini"));
}

inline mixture::Material nicr() { return from_data("NiCr"); }
inline mixture::Material tic() { return from_data("TiC"); }

}  // namespace cermet::test_materials
