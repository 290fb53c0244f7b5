#pragma once
// The resolved settings of one cermet-fe run (read once from the scene, then const), and the
// small deal.II-free pieces that the problem classes share: phase-map loading and the
// material field that gives each quadrature point its material.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/fe/material_point.hpp"
#include "cermet/io/parameters.hpp"
#include "cermet/mixture/material_law.hpp"
#include "cermet/mixture/phase_map.hpp"
#include "cermet/scene/interface_metric.hpp"
#include "cermet/scene/specimen.hpp"

namespace cermet::fe {

enum class Problem { Rve, Bending };
enum class LinearSolver { Auto, CgAmg, Direct };
/// How tightly each Newton correction is solved (docs/theory/fe-newton.md §2).
enum class Forcing { EisenstatWalker, Fixed };

struct NewtonSettings {
  int max_iterations = 40;
  double tolerance = 1e-10;  ///< on the scaled residual (see ElastoplasticProblem::newton)
  int max_cutbacks = 8;      ///< halvings of one load increment before giving up
  /// The first load increment as a fraction of the nominal one; later increments double after
  /// each converged one, up to the nominal (docs/theory/fe-newton.md §5).
  double first_increment = 0.5;
  double divergence_factor = 1e6;  ///< residual growth that counts as divergence
};

struct LinearSettings {
  LinearSolver solver = LinearSolver::Auto;
  unsigned direct_max_dofs = 100000;  ///< auto: direct below this size on one rank
  Forcing forcing = Forcing::EisenstatWalker;
  /// η_max of Eisenstat–Walker, or the fixed η. 0.01, not the 0.9 of smooth problems: a looser
  /// correction lets the plastic zone wander (first plastic step of the default bending scene:
  /// 17 Newton iterations at 0.1, 8 at 0.01 and with exact solves; docs/theory/fe-newton.md §2).
  double forcing_max = 0.01;
  double tolerance_floor = 1e-12;  ///< smallest relative CG tolerance of the forcing term
  int max_iterations = 10000;
  /// AMG reuse: the hierarchy is rebuilt when a solve needs more than this factor times the
  /// iterations per decade of residual reduction that the fresh hierarchy needed.
  double amg_rebuild_factor = 1.5;
  bool amg_rotation_mode = true;  ///< near-null space: translations and the in-plane rotation
  int amg_smoother_sweeps = 2;    ///< Chebyshev sweeps per level
  /// Couplings weaker than this fraction of the diagonal are dropped in aggregation. 1e-4, not
  /// step-42's 0.02: the plastic tangent's weak directions must stay in the aggregates (measured,
  /// docs/theory/fe-newton.md §3: 16 % fewer CG iterations and 30 % less solve time).
  double amg_aggregation_threshold = 1e-4;
};

struct Settings {
  Problem problem = Problem::Bending;
  scene::Specimen specimen;
  scene::BendingFixture fixture;
  bool plasticity = true;

  int degree = 2;      ///< polynomial degree of the displacement
  int refinement = 0;  ///< cell edge = pixel · 2^(−refinement)
  bool bbar = false;   ///< projected dilatation (Q2/P1), resolved from [fe] dilatation
  NewtonSettings newton;
  LinearSettings linear;
  int load_steps = 20;
  double contact_penalty = 10;  ///< × E_binder / h_cell (cylinder contact)
  /// The load points: the MCA's load patch (bending.load_contact = patch), or rigid cylinders
  /// with penalty contact (the other laws, which have no continuum counterpart).
  bool load_patch = true;
  double patch_half_width_m = 3e-6;
  double patch_stiffness_Pa = 300e9;  ///< N/m per m of penetration

  std::optional<std::filesystem::path> phase_map, compare_phase_map;
  mixture::Phase homogeneous_phase = mixture::Phase::Binder;
  double homogeneous_pixel_m = 1e-6;

  // Problem A.
  std::optional<std::array<double, 4>> rve_window_m;  ///< x0, y0, width, height
  double rve_max_strain = 0.01;
  double rve_slope_fit_start = 0.5;
  bool rve_elastic_stiffness = true;

  // Post-processing and output.
  std::optional<std::filesystem::path> sample_points;
  double grid_spacing_m = 0;  ///< 0: one sample per pixel centre
  std::vector<std::array<double, 2>> probe_points_m;
  /// The interface-gradient operator's keys and region (docs/theory/interface-gradient.md):
  /// bending, the central part away from the cylinders; RVE, the whole window.
  scene::InterfaceMetricSettings interface_metric;
  mixture::GradientRegion metric_region;
  bool output_fields = true;
  int output_every = 0;

  std::string origin;  ///< the scene file, for messages
};

Settings read_settings(const io::Parameters& params);
nlohmann::json to_json(const Settings& s);

/// The phase map of the run: the given one, the file of [fe] phase_map, or a homogeneous map of
/// the specimen (bending) / of 16 × 16 pixels (RVE).
mixture::PhaseMap load_phase_map(const Settings& s,
                                 const std::optional<std::filesystem::path>& file,
                                 const io::Parameters& params, const std::string& key);

/// Material of the points of a phase map: phase and nano content by direct pixel lookup; inside
/// graded (transition) pixels the TiC fraction c is interpolated bilinearly between pixel centres,
/// so that a wide interface is graded at quadrature-point resolution, not staircased by pixels.
/// Void pixels get an ersatz elastic material 1e-6 × the binder's stiffness.
class MaterialField {
 public:
  MaterialField(const mixture::PhaseMap& map, const mixture::MaterialLaw& law, bool plasticity);
  struct Point {
    PointMaterial material;
    mixture::Phase phase = mixture::Phase::Binder;
    float tic_fraction = 0;
  };
  Point at(double x_m, double y_m) const;
  double reference_modulus_Pa() const { return law_.binder.youngs_modulus_Pa; }

 private:
  double interpolated_c(double x_m, double y_m) const;
  const mixture::PhaseMap& map_;
  const mixture::MaterialLaw& law_;
  bool plasticity_;
};

/// True for the phases that form particles (TiC mesoparticles and secondary TiC).
inline bool is_particle(mixture::Phase p) {
  return p == mixture::Phase::TiC || p == mixture::Phase::TiCSecondary;
}

}  // namespace cermet::fe
