// Reads the installed binder material through the installed library and prints E and σ_t.
#include <cstdio>

#include "cermet/io/build_info.hpp"
#include "cermet/mixture/material.hpp"

int main() {
  const auto m = cermet::mixture::read_material(CERMET_DATA "/materials/NiCr.ini");
  std::printf("version %s\nE_GPa %.6g\ntensile_strength_MPa %.6g\n",
              cermet::io::build_info().version.c_str(), m.youngs_modulus_Pa * 1e-9,
              m.tensile_strength_Pa() * 1e-6);
  return 0;
}
