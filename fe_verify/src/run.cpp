#include <cstdio>

#include "cermet/fe/fe_run.hpp"
#include "cermet/io/errors.hpp"
#include "cermet/mixture/area_fractions.hpp"
#include "problems.h"
#include "sampling.h"
#include "settings.h"

namespace cermet::fe {

namespace {

nlohmann::json describe_map(const mixture::PhaseMap& map, const std::string& source) {
  const auto counts = map.phase_counts();
  nlohmann::json phases;
  for (int p = 0; p < mixture::kPhaseCount; ++p)
    phases[mixture::to_string(static_cast<mixture::Phase>(p))] = counts[p];
  return {{"source", source},
          {"nx", map.nx},
          {"ny", map.ny},
          {"pixel_size_um", map.pixel_size_m * 1e6},
          {"width_um", map.width_m() * 1e6},
          {"height_um", map.height_m() * 1e6},
          {"tic_area_fraction", map.tic_area_fraction()},
          {"area_fractions", mixture::to_json(mixture::area_fractions(map))},
          {"phase_pixels", phases},
          {"seed", map.seed},
          {"generator", map.generator}};
}

void print_bench(const nlohmann::json& problem, const std::string& label) {
  const auto& d = problem.at("discretisation");
  const auto& t = problem.at("timings");
  std::printf("%-10s %10s %9s %9s %11s %9s %9s %7s %7s %7s %8s %6s %9s %6s\n", "problem", "dofs",
              "cell_um", "setup_s", "assembly_s", "precond_s", "solve_s", "builds", "newton",
              "linear", "max_lin", "incr", "dofs/s", "ranks");
  const double linear_s = t.at("preconditioner_s").get<double>() + t.at("solve_s").get<double>();
  const double dofs = d.at("dofs").get<double>();
  // Throughput of the linear algebra: DoFs times Newton corrections per second of setup + solve.
  const double throughput = linear_s > 0 ? dofs * t.at("newton_iterations").get<int>() / linear_s : 0;
  std::printf("%-10s %10.0f %9.4g %9.3f %11.3f %9.3f %9.3f %7d %7d %7d %8d %6d %9.3g %6d\n",
              label.c_str(), dofs, d.at("cell_size_um").get<double>(),
              t.at("setup_s").get<double>(), t.at("assembly_s").get<double>(),
              t.at("preconditioner_s").get<double>(), t.at("solve_s").get<double>(),
              t.at("preconditioner_builds").get<int>(), t.at("newton_iterations").get<int>(),
              t.at("linear_iterations").get<int>(),
              t.at("max_linear_iterations_per_solve").get<int>(),
              t.at("load_increments").get<int>(), throughput, d.at("mpi_ranks").get<int>());
}

}  // namespace

nlohmann::json run(const io::Parameters& params, const RunContext& context,
                   const mixture::PhaseMap* map_in, const mixture::PhaseMap* compare_in) {
  const Settings settings = read_settings(params);
  const mixture::MaterialLaw law = mixture::read_material_law(params);

  mixture::PhaseMap map_storage, compare_storage;
  const mixture::PhaseMap* map = map_in;
  std::string map_source = "given";
  if (!map) {
    map_storage = load_phase_map(settings, settings.phase_map, params, "fe.phase_map");
    map = &map_storage;
    map_source = settings.phase_map ? settings.phase_map->string() : "homogeneous";
  }
  const mixture::PhaseMap* compare = compare_in;
  if (!compare && settings.compare_phase_map) {
    if (settings.problem != Problem::Rve)
      params.fail("fe.compare_phase_map", "only the RVE problem compares two maps",
                  "fe.problem = rve");
    compare_storage =
        load_phase_map(settings, settings.compare_phase_map, params, "fe.compare_phase_map");
    compare = &compare_storage;
  }
  // A bad point file is an input error: find it before the solve, not after.
  if (settings.sample_points) (void)read_points_csv(*settings.sample_points);

  nlohmann::json j;
  j["settings"] = to_json(settings);
  j["specimen"] = scene::to_json(settings.specimen);
  j["materials"] = {{"binder", mixture::to_json(law.binder)},
                    {"ceramic", mixture::to_json(law.ceramic)}};
  j["phase_map"] = describe_map(*map, map_source);
  if (compare)
    j["compare_phase_map"] =
        describe_map(*compare, compare_in ? "given" : settings.compare_phase_map->string());
  if (settings.problem == Problem::Rve) {
    j["rve"] = run_rve(settings, law, *map, compare, context);
    if (context.bench && ParallelSession::rank() == 0) print_bench(j["rve"]["main"], "rve");
  } else {
    j["fixture"] = scene::to_json(settings.fixture);
    j["bending"] = run_bending(settings, law, *map, context);
    if (context.bench && ParallelSession::rank() == 0) print_bench(j["bending"], "bending");
  }
  return j;
}

}  // namespace cermet::fe
