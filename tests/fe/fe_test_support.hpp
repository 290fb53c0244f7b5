#pragma once
// Helpers of the FE verification tests: a scene from --set style overrides, a run on a map made
// in code, material files in a temporary folder.
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/fe/fe_run.hpp"
#include "cermet/fe/synthetic_maps.hpp"
#include "cermet/io/parameters.hpp"

namespace fe_test {

inline cermet::io::Parameters scene(const std::vector<std::string>& overrides) {
  cermet::io::ParameterSchema schema;
  cermet::fe::declare_fe_parameters(schema);
  return cermet::io::Parameters::parse(schema, "", "", overrides);
}

inline nlohmann::json run(const std::vector<std::string>& overrides,
                          const cermet::mixture::PhaseMap* map = nullptr,
                          const cermet::mixture::PhaseMap* compare = nullptr) {
  cermet::fe::RunContext context;
  context.quiet = true;
  return cermet::fe::run(scene(overrides), context, map, compare);
}

inline std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "cermet_fe_tests";
  std::filesystem::create_directories(dir);
  return dir;
}

/// A material file with the NiCr keys of data/materials/NiCr.ini.
inline std::string material_file(const std::string& name, double E_GPa, double nu, double yield_MPa,
                                 double Et_GPa, double tensile_MPa = 700) {
  const auto path = temp_dir() / (name + ".ini");
  std::ofstream out(path);
  out << "[material]\nname = " << name << "\nE_GPa = " << E_GPa << "\npoisson_ratio = " << nu
      << "\ndensity_kg_per_m3 = 8400\nyield_stress_MPa = " << yield_MPa
      << "\ntangent_modulus_GPa = " << Et_GPa
      << "\nultimate_strain = 0.25\ntensile_strength_MPa = " << tensile_MPa
      << "\nstrength_ratio = 3\n";
  return path.string();
}

}  // namespace fe_test
