// Material records: the shipped files, the response function Φ, and validation of bad values.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/mixture/material.hpp"

using namespace cermet::mixture;
namespace fs = std::filesystem;

namespace {
const fs::path kData = CERMET_TEST_DATA_DIR;

std::string error_of(const std::string& body) {
  // One file per test and process: ctest runs the tests of this suite in parallel, and a shared
  // name let one test read the record another was writing.
  const fs::path f = fs::temp_directory_path() /
                     ("cermet_test_material_" +
                      std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                      "_" + std::to_string(::getpid()) + ".ini");
  std::ofstream(f) << "[material]\n" << body;
  try {
    read_material(f);
  } catch (const cermet::io::InputError& e) {
    fs::remove(f);
    return e.what();
  }
  fs::remove(f);
  return "";
}

const std::string kGood =
    "E_GPa = 210\npoisson_ratio = 0.3\ndensity_kg_per_m3 = 8400\nyield_stress_MPa = 350\n"
    "tangent_modulus_GPa = 2\nultimate_strain = 0.25\ntensile_strength_MPa = 700\n";
}  // namespace

TEST(Material, ShippedNiCrHasThePapersStrengths) {
  const Material m = read_material(kData / "materials/NiCr.ini");
  EXPECT_DOUBLE_EQ(m.tensile_strength_Pa(), 700e6);  // paper section 3
  EXPECT_DOUBLE_EQ(m.strength_ratio, 3.0);
  EXPECT_DOUBLE_EQ(m.compressive_strength_Pa, 2100e6);
  EXPECT_FALSE(m.elastic_brittle());
  // H = E·E_t/(E − E_t) = 210·2/208 GPa.
  EXPECT_NEAR(m.hardening_modulus_Pa(), 210e9 * 2e9 / 208e9, 1.0);
}

TEST(Material, ShippedTiCIsElasticBrittle) {
  const Material m = read_material(kData / "materials/TiC.ini");
  EXPECT_TRUE(m.elastic_brittle());
  EXPECT_DOUBLE_EQ(m.compressive_strength_Pa, 10000e6);
  EXPECT_DOUBLE_EQ(m.tensile_strength_Pa(), 2000e6);
}

TEST(Material, ResponseFunctionIsPiecewiseLinear) {
  const Material m = read_material(kData / "materials/NiCr.ini");
  EXPECT_NEAR(response_stress_Pa(m, 1e-3), 210e6, 1e-3);  // elastic: E·ε
  const double eps_y = 350.0 / 210000.0;
  // hardening branch: σ_y + E_t (ε − ε_y), hand-computed 366.667 MPa at ε = 0.01
  EXPECT_NEAR(response_stress_Pa(m, 0.01), 350e6 + 2e9 * (0.01 - eps_y), 1e-3);
  EXPECT_NEAR(response_stress_Pa(m, 0.01) / 1e6, 366.667, 1e-3);
  EXPECT_EQ(response_stress_Pa(m, 0.26), 0.0);  // beyond ε_u
}

TEST(Material, GoodRecordReads) { EXPECT_EQ(error_of(kGood + "strength_ratio = 3\n"), ""); }

TEST(Material, BadValuesNameTheirKey) {
  const auto with = [&](const std::string& key, const std::string& value) {
    std::string body = kGood + "strength_ratio = 3\n";
    const auto pos = body.find(key + " = ");
    if (pos == std::string::npos) return body + key + " = " + value + "\n";
    const auto end = body.find('\n', pos);
    return body.replace(pos, end - pos, key + " = " + value);
  };
  EXPECT_NE(error_of(with("E_GPa", "0")).find("material.E_GPa"), std::string::npos);
  EXPECT_NE(error_of(with("poisson_ratio", "0.5")).find("material.poisson_ratio"),
            std::string::npos);
  EXPECT_NE(error_of(with("poisson_ratio", "-1")).find("material.poisson_ratio"),
            std::string::npos);
  EXPECT_NE(error_of(with("tangent_modulus_GPa", "210")).find("material.tangent_modulus_GPa"),
            std::string::npos);
  EXPECT_NE(error_of(with("ultimate_strain", "0.001")).find("material.ultimate_strain"),
            std::string::npos);
  EXPECT_NE(error_of(with("strength_ratio", "0.9")).find("material.strength_ratio"),
            std::string::npos);
  EXPECT_NE(error_of(kGood).find("material.strength_ratio"), std::string::npos);  // missing
}
