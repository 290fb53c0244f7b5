// Problem A: a window of the phase map as a periodic representative volume element.
//
// The displacement is u = Ē·x + ũ with ũ periodic (constrained between opposite faces), one
// interior vertex pinned against the rigid translation. Ē has three in-plane components; each is
// either prescribed (strain control) or an unknown whose conjugate mean stress is prescribed
// (stress control). Newton solves for ũ and the free components of Ē together, eliminating the
// latter by a Schur complement:
//     [ K   B ] [dũ]   = −[ r     ]       B_j = ∫ B̄ᵀ C E_j,  D_jk = ∫ E_j : C : E_k,
//     [ Bᵀ  D ] [dĒ]      [ g − ĝ ]       g_j = ∫ σ : E_j  (|Y| × the mean stress component).
// The same Schur complement at the elastic state, S = D − BᵀK⁻¹B, is |Y| times the effective
// stiffness (in the basis E_j): one factorisation/preconditioner serves the three unit strains.
#include <deal.II/base/timer.h>
#include <deal.II/lac/full_matrix.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "elastoplastic.h"
#include "postprocess.h"
#include "problems.h"

namespace cermet::fe {

using namespace dealii;

namespace {

/// 2D ("area") bulk and shear moduli of a material in the chosen plane model.
std::pair<double, double> moduli_2d(const mixture::Material& m, scene::PlaneModel plane) {
  const double G = m.shear_modulus_Pa();
  const double K = plane == scene::PlaneModel::PlaneStrain
                       ? m.lame_lambda_Pa() + G
                       : m.youngs_modulus_Pa / (2.0 * (1.0 - m.poisson_ratio));
  return {K, G};
}

/// 2D Hashin–Shtrikman bounds (2D moduli K, G): matrix m softer than inclusion i, inclusion area
/// fraction f. Returns {K−, K+, G−, G+}.
std::array<double, 4> hashin_shtrikman_2d(double Km, double Gm, double Ki, double Gi, double f) {
  const auto K_bound = [](double K1, double G1, double K2, double f2) {
    return K1 + f2 / (1.0 / (K2 - K1) + (1.0 - f2) / (K1 + G1));
  };
  const auto G_bound = [](double K1, double G1, double G2, double f2) {
    return G1 + f2 / (1.0 / (G2 - G1) + (1.0 - f2) * (K1 + 2.0 * G1) / (2.0 * G1 * (K1 + G1)));
  };
  return {K_bound(Km, Gm, Ki, f), K_bound(Ki, Gi, Km, 1.0 - f), G_bound(Km, Gm, Gi, f),
          G_bound(Ki, Gi, Gm, 1.0 - f)};
}

}  // namespace

class RveProblem : public ElastoplasticProblem {
 public:
  RveProblem(const Settings& s, const mixture::PhaseMap& map, const mixture::MaterialLaw& law,
             PixelWindow window, const std::string& label, const RunContext& context)
      : ElastoplasticProblem(s, map, law, window, /*periodic=*/true, label, context) {}

  nlohmann::json run(const std::filesystem::path& dir, const std::string& prefix);

  Mandel4 macro_strain() const override { return {macro_[0], macro_[1], 0.0, kSqrt2 * macro_[2]}; }

 private:
  struct CurvePoint {
    std::array<double, 3> strain;  ///< Ē_xx, Ē_yy, Ē_xy (tensor)
    Mandel4 stress;                ///< mean stress
    double plastic_area_fraction;
  };

  void set_load(double load) override { macro_[0] = load * settings_.rve_max_strain; }
  void make_problem_constraints(AffineConstraints<double>& c) override {
    pin_vertex(c, Point<2>(0.5 * (x0_m_ + x1_m_), 0.5 * (y0_m_ + y1_m_)), {0, 1});
  }
  double extra_residual() const override;
  double extra_residual_norm() const override;
  void compute_newton_update(double linear_tolerance, Vector& update) override;
  void apply_extra_update(double alpha) override {
    for (int j = 0; j < 3; ++j) macro_[j] = macro_start_[j] + alpha * macro_update_[j];
  }
  void save_converged_state() override {
    previous_macro_ = converged_macro_;
    converged_macro_ = macro_;
  }
  void restore_converged_state() override { macro_ = converged_macro_; }
  void extrapolate_extra_unknowns(double f) override {
    for (int j = 0; j < 3; ++j)
      if (free_[j])
        macro_[j] = converged_macro_[j] + f * (converged_macro_[j] - previous_macro_[j]);
  }
  std::string describe_state(double) const override;

  nlohmann::json effective_stiffness();
  nlohmann::json uniaxial_curve(const std::filesystem::path& dir, const std::string& prefix,
                                StressField& field);
  Mandel4 mean_stress_tensor() const {
    Mandel4 s;
    for (int d = 0; d < 4; ++d) s[d] = stress_integral_[d] / area_;
    return s;
  }

  std::array<double, 3> macro_{}, converged_macro_{}, previous_macro_{};
  std::array<double, 3> macro_start_{}, macro_update_{};  ///< of the current line search
  std::array<bool, 3> free_{false, true, true};           ///< uniaxial stress: Σ_yy = Σ_xy = 0
  std::vector<CurvePoint> curve_;
};

double RveProblem::extra_residual() const {
  double worst = 0;
  for (int j = 0; j < 3; ++j)
    if (free_[j]) worst = std::max(worst, std::abs(macro_stress_[j]));
  return stress_magnitude_integral_ > 0 ? worst / stress_magnitude_integral_
                                        : (worst > 0 ? 1.0 : 0.0);
}

double RveProblem::extra_residual_norm() const {
  // g_j = ∫ σ:E_j has the units of |r| times a length: divide by √|Y|.
  double sum = 0;
  for (int j = 0; j < 3; ++j)
    if (free_[j]) sum += macro_stress_[j] * macro_stress_[j];
  return area_ > 0 ? std::sqrt(sum / area_) : 0.0;
}

void RveProblem::compute_newton_update(double eta, Vector& update) {
  prepare_linear_solver();
  std::vector<unsigned> f;
  for (unsigned j = 0; j < 3; ++j)
    if (free_[j]) f.push_back(j);
  Vector y(locally_owned_dofs_, mpi_communicator_);
  solve_linear(system_rhs_, y, eta);  // y = −K⁻¹ r
  std::vector<Vector> X(f.size(), Vector(locally_owned_dofs_, mpi_communicator_));
  for (unsigned a = 0; a < f.size(); ++a) solve_linear(macro_coupling_[f[a]], X[a], eta);
  // (D − BᵀX) dĒ = −(g − ĝ) − Bᵀy, then dũ = y − X dĒ.
  FullMatrix<double> S(f.size(), f.size());
  dealii::Vector<double> rhs(f.size()), dE(f.size());
  for (unsigned a = 0; a < f.size(); ++a) {
    rhs(a) = -macro_stress_[f[a]] - (macro_coupling_[f[a]] * y);
    for (unsigned b = 0; b < f.size(); ++b)
      S(a, b) = macro_stiffness_(f[a], f[b]) - (macro_coupling_[f[a]] * X[b]);
  }
  if (!f.empty()) {
    FullMatrix<double> Sinv(f.size(), f.size());
    Sinv.invert(S);
    Sinv.vmult(dE, rhs);
  }
  macro_start_ = macro_;
  macro_update_ = {};
  for (unsigned a = 0; a < f.size(); ++a) {
    y.add(-dE(a), X[a]);
    macro_update_[f[a]] = dE(a);
  }
  constraints_.distribute(y);
  update = y;
}

std::string RveProblem::describe_state(double) const {
  std::ostringstream os;
  const Mandel4 s = mean_stress_tensor();
  os << "E_xx = " << macro_[0] << ", Sigma_xx = " << s[0] * 1e-6 << " MPa, plastic area "
     << 100.0 * plastic_area_fraction() << " %";
  return os.str();
}

nlohmann::json RveProblem::effective_stiffness() {
  macro_ = {};
  solution_ = 0;
  increment_cost_ = {};
  assemble_system();
  prepare_linear_solver();
  std::array<Vector, 3> X;
  for (unsigned j = 0; j < 3; ++j) {
    X[j].reinit(locally_owned_dofs_, mpi_communicator_);
    solve_linear(macro_coupling_[j], X[j], settings_.linear.tolerance_floor);
  }
  timings_.linear_algebra.add(increment_cost_);
  // |Y|·C_eff in the basis E_j, then Voigt form [σxx σyy σxy] = C [εxx εyy γxy].
  FullMatrix<double> S(3, 3), C(3, 3), compliance(3, 3);
  for (unsigned a = 0; a < 3; ++a)
    for (unsigned b = 0; b < 3; ++b) S(a, b) = macro_stiffness_(a, b) - (macro_coupling_[a] * X[b]);
  const double factor[3] = {1.0, 1.0, 0.5};  // E_xy has γ = 2
  for (unsigned a = 0; a < 3; ++a)
    for (unsigned b = 0; b < 3; ++b)
      C(a, b) = 0.5 * (S(a, b) + S(b, a)) * factor[a] * factor[b] / area_;
  compliance.invert(C);
  const double K_strain = 0.25 * (C(0, 0) + C(0, 1) + C(1, 0) + C(1, 1));
  const double K_stress =
      1.0 / (compliance(0, 0) + compliance(0, 1) + compliance(1, 0) + compliance(1, 1));
  nlohmann::json j;
  nlohmann::json rows = nlohmann::json::array();
  for (unsigned a = 0; a < 3; ++a) rows.push_back({C(a, 0) * 1e-9, C(a, 1) * 1e-9, C(a, 2) * 1e-9});
  j["voigt_GPa"] = rows;
  j["voigt_order"] = "[sigma_xx, sigma_yy, sigma_xy] = C [eps_xx, eps_yy, gamma_xy]";
  j["bulk_modulus_2d_GPa"] = {{"strain_controlled", K_strain * 1e-9},
                              {"stress_controlled", K_stress * 1e-9}};
  j["shear_modulus_GPa"] = C(2, 2) * 1e-9;
  j["uniaxial_modulus_GPa"] = 1.0 / compliance(0, 0) * 1e-9;

  // Hashin–Shtrikman bounds when the window holds only binder (n = 0) and ceramic.
  std::size_t ceramic = 0, binder = 0, other = 0;
  for (int iy = window_.iy0; iy < window_.iy0 + window_.ny; ++iy)
    for (int ix = window_.ix0; ix < window_.ix0 + window_.nx; ++ix) {
      const auto p = map_.phase_at(ix, iy);
      const bool nano = map_.nano_fraction[map_.index(ix, iy)] > 0;
      if (is_particle(p))
        ++ceramic;
      else if (p == mixture::Phase::Binder && !nano)
        ++binder;
      else
        ++other;
    }
  const double f = double(ceramic) / double(ceramic + binder + other);
  j["ceramic_area_fraction"] = f;
  if (other == 0 && ceramic > 0 && binder > 0) {
    const auto [Km, Gm] = moduli_2d(law_.binder, settings_.specimen.plane);
    const auto [Ki, Gi] = moduli_2d(law_.ceramic, settings_.specimen.plane);
    if ((Ki - Km) * (Gi - Gm) > 0) {
      const auto hs = Ki > Km ? hashin_shtrikman_2d(Km, Gm, Ki, Gi, f)
                              : hashin_shtrikman_2d(Ki, Gi, Km, Gm, 1.0 - f);
      j["hashin_shtrikman_GPa"] = {{"bulk_lower", hs[0] * 1e-9},
                                   {"bulk_upper", hs[1] * 1e-9},
                                   {"shear_lower", hs[2] * 1e-9},
                                   {"shear_upper", hs[3] * 1e-9}};
      j["bulk_within_bounds"] = hs[0] <= K_stress && K_strain <= hs[1];
    }
  }
  return j;
}

nlohmann::json RveProblem::uniaxial_curve(const std::filesystem::path& dir,
                                          const std::string& prefix, StressField& field) {
  std::vector<double> targets;
  for (int k = 1; k <= settings_.load_steps; ++k)
    targets.push_back(double(k) / settings_.load_steps);
  macro_ = {};
  converged_macro_ = previous_macro_ = {};
  solution_ = 0;
  curve_.clear();
  curve_.push_back({{0, 0, 0}, {0, 0, 0, 0}, 0});
  unsigned written = 0;
  follow_load_path(targets, [&](double, int target) {
    curve_.push_back({macro_, mean_stress_tensor(), plastic_area_fraction()});
    const bool last = target == static_cast<int>(targets.size()) - 1;
    if (!dir.empty() && settings_.output_fields && target >= 0 &&
        (last || (settings_.output_every > 0 && (target + 1) % settings_.output_every == 0))) {
      Timer t;
      field.update();
      field.write(dir, prefix + "rve", written++, macro_[0]);
      timings_.output_s += t.wall_time();
    }
  });

  // Hardening slope: least squares over the points from rve.slope_fit_start of the final strain.
  const double from = settings_.rve_slope_fit_start * settings_.rve_max_strain;
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& p : curve_)
    if (p.strain[0] >= from - 1e-15) {
      n += 1, sx += p.strain[0], sy += p.stress[0], sxx += p.strain[0] * p.strain[0],
          sxy += p.strain[0] * p.stress[0];
    }
  const double slope = n >= 2 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : 0.0;

  nlohmann::json j;
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : curve_)
    curve.push_back({{"strain_xx", p.strain[0]},
                     {"stress_xx_MPa", p.stress[0] * 1e-6},
                     {"stress_yy_MPa", p.stress[1] * 1e-6},
                     {"stress_xy_MPa", p.stress[3] / kSqrt2 * 1e-6},
                     {"strain_yy", p.strain[1]},
                     {"plastic_area_fraction", p.plastic_area_fraction}});
  j["control"] = "E_xx prescribed, Sigma_yy = Sigma_xy = 0 (uniaxial mean stress)";
  j["curve"] = curve;
  j["hardening_slope_GPa"] = slope * 1e-9;
  j["slope_fit_from_strain"] = from;
  j["final_stress_MPa"] = curve_.back().stress[0] * 1e-6;

  // A homogeneous window in plane stress must reproduce the material's response function Φ.
  bool homogeneous = true;
  const std::size_t k0 = map_.index(window_.ix0, window_.iy0);
  for (int iy = window_.iy0; iy < window_.iy0 + window_.ny; ++iy)
    for (int ix = window_.ix0; ix < window_.ix0 + window_.nx; ++ix) {
      const std::size_t k = map_.index(ix, iy);
      homogeneous &= map_.phase[k] == map_.phase[k0] &&
                     map_.tic_fraction[k] == map_.tic_fraction[k0] &&
                     map_.nano_fraction[k] == map_.nano_fraction[k0];
    }
  if (homogeneous && settings_.specimen.plane == scene::PlaneModel::PlaneStress) {
    const auto m = law_.at_pixel(map_, k0);
    if (m) {
      double worst = 0;
      for (const auto& p : curve_) {
        if (p.strain[0] == 0) continue;
        const double phi = settings_.plasticity && !m->elastic_brittle()
                               ? mixture::response_stress_Pa(*m, p.strain[0])
                               : m->youngs_modulus_Pa * p.strain[0];
        worst = std::max(worst, std::abs(p.stress[0] - phi) / std::abs(phi));
      }
      j["response_function_max_rel_error"] = worst;
    }
  }

  if (!dir.empty() && is_root()) {
    std::ofstream csv(dir / (prefix + "rve_curve.csv"));
    csv << std::setprecision(12)
        << "strain_xx,strain_yy,strain_xy,stress_xx_MPa,stress_yy_MPa,stress_zz_MPa,stress_xy_MPa,"
           "plastic_area_fraction\n";
    for (const auto& p : curve_)
      csv << p.strain[0] << ',' << p.strain[1] << ',' << p.strain[2] << ',' << p.stress[0] * 1e-6
          << ',' << p.stress[1] * 1e-6 << ',' << p.stress[2] * 1e-6 << ','
          << p.stress[3] / kSqrt2 * 1e-6 << ',' << p.plastic_area_fraction << '\n';
    io::check_written(csv, dir / (prefix + "rve_curve.csv"));
  }
  return j;
}

nlohmann::json RveProblem::run(const std::filesystem::path& dir, const std::string& prefix) {
  setup();
  nlohmann::json j;
  j["discretisation"] = describe_discretisation();
  if (settings_.rve_elastic_stiffness) j["effective_stiffness"] = effective_stiffness();
  StressField field(*this);
  field.set_time_axis("macro_strain_xx");
  j["uniaxial"] = uniaxial_curve(dir, prefix, field);
  Timer t;
  field.update();
  j["postprocess"] = postprocess(*this, field, dir, prefix, {"macro_strain_xx", macro_[0]});
  timings_.postprocess_s += t.wall_time();
  if (!dir.empty()) j["fields"] = field.finish(dir, prefix + "rve");
  j["newton"] = describe_newton();
  j["plastic_area_fraction"] = plastic_area_fraction();
  j["max_eq_plastic_strain"] = max_eq_plastic_strain();
  j["timings"] = timings_.to_json();
  return j;
}

namespace {

PixelWindow rve_window(const Settings& s, const mixture::PhaseMap& map) {
  PixelWindow w{0, 0, map.nx, map.ny};
  if (!s.rve_window_m) return w;
  const auto& r = *s.rve_window_m;
  const double h = map.pixel_size_m;
  w.ix0 = static_cast<int>(std::lround(r[0] / h));
  w.iy0 = static_cast<int>(std::lround(r[1] / h));
  w.nx = static_cast<int>(std::lround(r[2] / h));
  w.ny = static_cast<int>(std::lround(r[3] / h));
  if (w.ix0 < 0 || w.iy0 < 0 || w.nx < 2 || w.ny < 2 || w.ix0 + w.nx > map.nx ||
      w.iy0 + w.ny > map.ny) {
    std::ostringstream os;
    os << "the window does not fit in the " << map.width_m() * 1e6 << " x " << map.height_m() * 1e6
       << " um map";
    throw io::InputError(io::input_message(s.origin, "rve.window_um", os.str(),
                                           "x0, y0, width, height inside the map, >= 2 pixels"));
  }
  return w;
}

}  // namespace

nlohmann::json run_rve(const Settings& s, const mixture::MaterialLaw& law,
                       const mixture::PhaseMap& map, const mixture::PhaseMap* compare,
                       const RunContext& context) {
  nlohmann::json j;
  {
    RveProblem rve(s, map, law, rve_window(s, map), "rve", context);
    j["main"] = rve.run(context.output_dir, "");
  }
  if (compare) {
    RveProblem rve(s, *compare, law, rve_window(s, *compare), "rve (compare map)", context);
    j["compare"] = rve.run(context.output_dir, "compare_");
    const double a = j["main"]["uniaxial"]["hardening_slope_GPa"];
    const double b = j["compare"]["uniaxial"]["hardening_slope_GPa"];
    j["hardening_slope_ratio_compare_to_main"] = a != 0 ? b / a : 0.0;
  }
  return j;
}

}  // namespace cermet::fe
