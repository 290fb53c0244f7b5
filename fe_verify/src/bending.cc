// Problem B: three-point bending of the specimen (docs/theory/bending-test.md §1) up to the
// pre-fracture angle of the MCA–FE comparison (bending.comparison_angle_deg, paper Fig. 8: 3.5°).
//
// Load points (docs/theory/fe-newton.md §1). By default (bending.load_contact = patch) the MCA's
// load patches: a flat shoe at each cylinder pushes the face under it through the weighted mean
// penetration δ̄ (weight cos²(πt/2w)), force K·δ̄, so that both solvers load the specimen alike;
// in small strain δ̄ is linear in u and the tangent is rank one per patch. With the other laws
// (which have no continuum counterpart) the cylinders are rigid and frictionless, enforced by a
// penalty on the gap g = |x + u − c| − R at the face quadrature points: traction t = −k·g·n for
// g < 0, k = fe.contact_penalty · E_binder / h_cell, differentiated consistently for Newton.
// Two supports under the specimen at x = W/2 ± L/2, the mandrel on top at mid-span moving down
// by the deflection f (α = 2·arctan(2f/L)).
//
// The only rigid-body mode the load points leave free, the horizontal translation, is removed by
// pinning u_x at the bottom vertex under the mandrel. Before a support carries load (the first
// iterate) its stiffness would be missing and the tangent singular; then it enters the tangent
// anyway (patch: its one-sided derivative; cylinders: the point(s) with the smallest gap act as
// contacts at their current gap), so that one Newton step brings the support into contact. Such
// an iterate is never accepted as converged, so the regularisation cannot change a solution.
#include <deal.II/base/timer.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "elastoplastic.h"
#include "postprocess.h"
#include "problems.h"

namespace cermet::fe {

using namespace dealii;

class BendingProblem : public ElastoplasticProblem {
 public:
  BendingProblem(const Settings& s, const mixture::PhaseMap& map, const mixture::MaterialLaw& law,
                 const RunContext& context);
  nlohmann::json run(const std::filesystem::path& dir);

 private:
  struct Cylinder {
    std::string name;
    Point<2> centre;  ///< current position
    double radius_m = 0;
    types::boundary_id boundary = 0;
    // Per assembly:
    Tensor<1, 2> force_on_specimen_N_per_m;
    double active_points = 0;
    double min_gap_m = 0;
    double contact_x_min_m = 0, contact_x_max_m = 0;
    bool regularise = false;
    double band_m = 0;
  };
  /// A load patch (docs/theory/load-points.md §2, the MCA's default load-point law): a flat shoe
  /// tangent to cylinder c where it faces the specimen pushes the face under it through the
  /// weighted mean penetration δ̄ = ∫ψ(t/w) δ(t) dt / ∫ψ(t/w) dt, energy U = ½ K δ̄² for δ̄ > 0.
  /// In small strain δ is linear in u: δ̄ = δ̄₀ − n_y Σ_j a_j u_j over the y-DoFs j of the face,
  /// a_j = ∫ψ φ_j dt / ∫ψ dt, so that the force on DoF j is K δ̄ n_y a_j and the tangent the
  /// rank-one K a aᵀ: no contact set changes from one Newton iterate to the next.
  struct LoadPatch {
    std::vector<types::global_dof_index> dofs;  ///< y-DoFs under the patch (all ranks)
    std::vector<double> weights;                ///< a_j, Σ a_j = 1
    double normal_y = 1;                        ///< n_y: +1 supports (push up), −1 mandrel
    double face_y_m = 0, shoe_y_m = 0;          ///< reference face and current shoe heights
    double penetration_m = 0;                   ///< δ̄ at the current iterate
    bool in_tangent = false;                    ///< stiffness assembled (δ̄ > 0 or regularised)
  };
  void make_load_patches();
  void add_problem_couplings(DynamicSparsityPattern& dsp) override;
  void assemble_global_terms() override;

  struct LoadPoint {
    double deflection_m, angle_deg, force_N_per_m, support_reaction_N_per_m;
    int newton_iterations;
    double plastic_area_fraction;
  };

  void set_load(double load) override;
  void make_problem_constraints(AffineConstraints<double>& c) override {
    pin_vertex(c, Point<2>(mid_x_m_, y0_m_), {0});
  }
  void before_assembly() override;
  void assemble_boundary_terms(const typename DoFHandler<2>::active_cell_iterator& cell,
                               const dealii::Vector<double>& local_u, FullMatrix<double>& matrix,
                               dealii::Vector<double>& rhs, dealii::Vector<double>& scale) override;
  void after_assembly() override;
  std::string describe_state(double load) const override;
  /// A regularised iterate is never accepted as converged.
  bool iterate_admissible() const override {
    for (const auto& c : cylinders_)
      if (c.regularise) return false;
    return true;
  }

  double mandrel_force() const { return -cylinders_[2].force_on_specimen_N_per_m[1]; }
  double support_reaction() const {
    return cylinders_[0].force_on_specimen_N_per_m[1] + cylinders_[1].force_on_specimen_N_per_m[1];
  }
  /// Displacement at the face quadrature point q and the gap to a cylinder.
  template <class F>
  void for_each_contact_point(const typename DoFHandler<2>::active_cell_iterator& cell,
                              const dealii::Vector<double>& local_u, F&& f);
  nlohmann::json beam_theory_check(const StressField& field, double force) const;

  const double mid_x_m_;
  double final_deflection_m_ = 0, deflection_m_ = 0;
  double penalty_Pa_per_m_ = 0;
  std::array<Cylinder, 3> cylinders_;  ///< left support, right support, mandrel
  std::array<LoadPatch, 3> patches_;   ///< the same order (settings_.load_patch)
  QGauss<1> face_quadrature_;
  FEFaceValues<2> face_values_;
  std::vector<LoadPoint> curve_;
};

BendingProblem::BendingProblem(const Settings& s, const mixture::PhaseMap& map,
                               const mixture::MaterialLaw& law, const RunContext& context)
    : ElastoplasticProblem(s, map, law, PixelWindow{0, 0, map.nx, map.ny}, false, "bending",
                           context),
      mid_x_m_(0.5 * map.width_m()),
      face_quadrature_(s.degree + 2),
      face_values_(mapping_, fe_, face_quadrature_,
                   update_values | update_quadrature_points | update_JxW_values) {
  const auto& b = s.fixture;
  const double H = map.height_m();
  cylinders_[0].name = "left_support";
  cylinders_[0].centre = Point<2>(mid_x_m_ - 0.5 * b.span_m, -b.support_radius_m);
  cylinders_[0].radius_m = b.support_radius_m;
  cylinders_[0].boundary = 2;
  cylinders_[1].name = "right_support";
  cylinders_[1].centre = Point<2>(mid_x_m_ + 0.5 * b.span_m, -b.support_radius_m);
  cylinders_[1].radius_m = b.support_radius_m;
  cylinders_[1].boundary = 2;
  cylinders_[2].name = "mandrel";
  cylinders_[2].centre = Point<2>(mid_x_m_, H + b.mandrel_radius_m);
  cylinders_[2].radius_m = b.mandrel_radius_m;
  cylinders_[2].boundary = 3;
  final_deflection_m_ = b.deflection_m(b.comparison_angle_deg * M_PI / 180.0);
}

void BendingProblem::set_load(double load) {
  deflection_m_ = load * final_deflection_m_;
  cylinders_[2].centre[1] = map_.height_m() + cylinders_[2].radius_m - deflection_m_;
  patches_[2].shoe_y_m = map_.height_m() - deflection_m_;
}

// The weights a_j of every patch, from the locally owned faces, gathered on all ranks (a patch
// spans a few tens of faces: ~100 numbers).
void BendingProblem::make_load_patches() {
  const double w = settings_.patch_half_width_m, H = map_.height_m();
  for (int c = 0; c < 3; ++c) {
    patches_[c].normal_y = c < 2 ? 1.0 : -1.0;
    patches_[c].face_y_m = c < 2 ? 0.0 : H;
    patches_[c].shoe_y_m = patches_[c].face_y_m;
  }
  std::array<std::map<types::global_dof_index, double>, 3> local;
  std::array<double, 3> weight_integral{};
  std::vector<types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !cell->at_boundary()) continue;
    for (const unsigned face : cell->face_indices()) {
      if (!cell->face(face)->at_boundary()) continue;
      const auto id = cell->face(face)->boundary_id();
      if (id != 2 && id != 3) continue;
      bool near = false;
      for (int c = 0; c < 3; ++c)
        near |=
            cylinders_[c].boundary == id &&
            std::abs(cell->face(face)->center()[0] - cylinders_[c].centre[0]) < w + cell_size_m_;
      if (!near) continue;
      face_values_.reinit(cell, face);
      cell->get_dof_indices(dofs);
      for (int c = 0; c < 3; ++c) {
        if (cylinders_[c].boundary != id) continue;
        for (unsigned q = 0; q < face_quadrature_.size(); ++q) {
          const double t = face_values_.quadrature_point(q)[0] - cylinders_[c].centre[0];
          const double psi = scene::load_patch_weight(t / w) * face_values_.JxW(q);
          if (psi == 0) continue;
          weight_integral[c] += psi;
          for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i) {
            if (fe_.system_to_component_index(i).first != 1) continue;
            const double phi = face_values_.shape_value(i, q);
            if (phi != 0) local[c][dofs[i]] += psi * phi;
          }
        }
      }
    }
  }
  for (int c = 0; c < 3; ++c) {
    const double integral = Utilities::MPI::sum(weight_integral[c], mpi_communicator_);
    const std::vector<std::pair<types::global_dof_index, double>> mine(local[c].begin(),
                                                                       local[c].end());
    std::map<types::global_dof_index, double> all;
    for (const auto& part : Utilities::MPI::all_gather(mpi_communicator_, mine))
      for (const auto& [dof, value] : part) all[dof] += value;
    patches_[c].dofs.clear();
    patches_[c].weights.clear();
    for (const auto& [dof, value] : all) {
      patches_[c].dofs.push_back(dof);
      patches_[c].weights.push_back(value / integral);
    }
  }
}

void BendingProblem::add_problem_couplings(DynamicSparsityPattern& dsp) {
  if (!settings_.load_patch) return;
  make_load_patches();
  for (const auto& p : patches_)
    for (const auto i : p.dofs)
      if (locally_owned_dofs_.is_element(i))
        for (const auto j : p.dofs) dsp.add(i, j);
}

void BendingProblem::assemble_global_terms() {
  if (!settings_.load_patch) return;
  const double K = settings_.patch_stiffness_Pa;
  for (int c = 0; c < 3; ++c) {
    const LoadPatch& p = patches_[c];
    const double force = K * std::max(p.penetration_m, 0.0) * p.normal_y;  // on the specimen
    for (std::size_t a = 0; a < p.dofs.size(); ++a) {
      const auto i = p.dofs[a];
      if (!locally_owned_dofs_.is_element(i)) continue;
      system_rhs_(i) += force * p.weights[a];
      force_scale_(i) += std::abs(force * p.weights[a]);
      if (!p.in_tangent) continue;
      for (std::size_t b = 0; b < p.dofs.size(); ++b)
        system_matrix_.add(i, p.dofs[b], K * p.weights[a] * p.weights[b]);
    }
  }
}

template <class F>
void BendingProblem::for_each_contact_point(
    const typename DoFHandler<2>::active_cell_iterator& cell, const dealii::Vector<double>& local_u,
    F&& f) {
  for (const unsigned face : cell->face_indices()) {
    if (!cell->face(face)->at_boundary()) continue;
    const auto id = cell->face(face)->boundary_id();
    if (id != 2 && id != 3) continue;
    const double xc = cell->face(face)->center()[0];
    bool near = false;
    for (const auto& c : cylinders_)
      near |= c.boundary == id && std::abs(xc - c.centre[0]) < c.radius_m + 2.0 * cell_size_m_;
    if (!near) continue;
    face_values_.reinit(cell, face);
    for (unsigned q = 0; q < face_quadrature_.size(); ++q) {
      Tensor<1, 2> u;
      for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i)
        u[fe_.system_to_component_index(i).first] += local_u(i) * face_values_.shape_value(i, q);
      const Point<2> y = face_values_.quadrature_point(q) + u;
      for (auto& c : cylinders_) {
        if (c.boundary != id) continue;
        const Tensor<1, 2> r = y - c.centre;
        const double d = r.norm();
        f(c, q, y, d - c.radius_m, r / d, d);
      }
    }
  }
}

// A pre-pass over the contact faces finds which cylinders touch at the current iterate; one that
// does not gets the band regularisation described at the top.
void BendingProblem::before_assembly() {
  if (settings_.load_patch) {
    // δ̄ of each patch from the owned DoFs' share, summed over the ranks.
    std::array<double, 3> mean_u{};
    for (int c = 0; c < 3; ++c)
      for (std::size_t a = 0; a < patches_[c].dofs.size(); ++a)
        if (locally_owned_dofs_.is_element(patches_[c].dofs[a]))
          mean_u[c] += patches_[c].weights[a] * solution_(patches_[c].dofs[a]);
    for (int c = 0; c < 3; ++c) {
      LoadPatch& p = patches_[c];
      p.penetration_m = -p.normal_y * (Utilities::MPI::sum(mean_u[c], mpi_communicator_) +
                                       p.face_y_m - p.shoe_y_m);
      Cylinder& cyl = cylinders_[c];
      cyl.force_on_specimen_N_per_m = 0;
      cyl.force_on_specimen_N_per_m[1] =
          settings_.patch_stiffness_Pa * std::max(p.penetration_m, 0.0) * p.normal_y;
      cyl.active_points = p.penetration_m > 0 ? 1 : 0;
      cyl.min_gap_m = -p.penetration_m;
      cyl.contact_x_min_m = cyl.centre[0] - settings_.patch_half_width_m;
      cyl.contact_x_max_m = cyl.centre[0] + settings_.patch_half_width_m;
    }
    // A support that the pushing mandrel needs but that does not (yet) carry load enters the
    // tangent anyway (its one-sided derivative), so that the first iterate of a load step is not
    // singular; such an iterate is never accepted (iterate_admissible).
    const bool pushed = patches_[2].penetration_m > 0;
    for (int c = 0; c < 3; ++c) {
      cylinders_[c].regularise = c < 2 && pushed && patches_[c].penetration_m <= 0;
      patches_[c].in_tangent = patches_[c].penetration_m > 0 || cylinders_[c].regularise ||
                               (c == 2 && patches_[c].penetration_m >= 0);
    }
    return;
  }
  for (auto& c : cylinders_) {
    c.active_points = 0;
    c.min_gap_m = std::numeric_limits<double>::max();
  }
  dealii::Vector<double> local_u(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned() || !cell->at_boundary()) continue;
    cell->get_dof_values(solution_, local_u);
    for_each_contact_point(
        cell, local_u,
        [&](Cylinder& c, unsigned, const Point<2>&, double g, const Tensor<1, 2>&, double) {
          if (g < 0) c.active_points += 1;
          c.min_gap_m = std::min(c.min_gap_m, g);
        });
  }
  for (auto& c : cylinders_) {
    c.active_points = Utilities::MPI::sum(c.active_points, mpi_communicator_);
    c.min_gap_m = Utilities::MPI::min(c.min_gap_m, mpi_communicator_);
    c.band_m = c.min_gap_m + 1e-6 * cell_size_m_;  // the closest point(s)

    c.force_on_specimen_N_per_m = 0;
    c.contact_x_min_m = std::numeric_limits<double>::max();
    c.contact_x_max_m = -std::numeric_limits<double>::max();
  }
  // Only a support that is needed (the mandrel pushes) and does not yet touch is regularised.
  for (int s = 0; s < 2; ++s)
    cylinders_[s].regularise = cylinders_[s].active_points == 0 && cylinders_[2].active_points > 0;
  cylinders_[2].regularise = false;
  penalty_Pa_per_m_ = settings_.contact_penalty * law_.binder.youngs_modulus_Pa / cell_size_m_;
}

void BendingProblem::assemble_boundary_terms(
    const typename DoFHandler<2>::active_cell_iterator& cell, const dealii::Vector<double>& local_u,
    FullMatrix<double>& matrix, dealii::Vector<double>& rhs, dealii::Vector<double>& scale) {
  if (settings_.load_patch || !cell->at_boundary()) return;
  const double k = penalty_Pa_per_m_;
  const unsigned n = fe_.n_dofs_per_cell();
  for_each_contact_point(
      cell, local_u,
      [&](Cylinder& c, unsigned q, const Point<2>& y, double g, const Tensor<1, 2>& normal,
          double d) {
        // In a regularised iterate the band points act as contacts at their current gap (force may
        // pull), so that one Newton step closes the gap; such an iterate is never accepted.
        const bool active = g < 0 || (c.regularise && g < c.band_m);
        if (!active) return;
        const double w = face_values_.JxW(q);
        // Consistent linearisation of t = −k g n: dt = −k [n⊗n + (g/d)(I − n⊗n)] du.
        Tensor<2, 2> stiffness = k * outer_product(normal, normal);
        {
          stiffness += k * (g / d) * (unit_symmetric_tensor<2>() - outer_product(normal, normal));
          const Tensor<1, 2> traction = -k * g * normal;
          c.force_on_specimen_N_per_m += traction * w;
          c.contact_x_min_m = std::min(c.contact_x_min_m, y[0]);
          c.contact_x_max_m = std::max(c.contact_x_max_m, y[0]);
          for (unsigned i = 0; i < n; ++i) {
            const unsigned ci = fe_.system_to_component_index(i).first;
            const double f = face_values_.shape_value(i, q) * traction[ci] * w;
            rhs(i) += f;
            scale(i) += std::abs(f);
          }
        }
        for (unsigned i = 0; i < n; ++i) {
          const unsigned ci = fe_.system_to_component_index(i).first;
          const double phi_i = face_values_.shape_value(i, q);
          if (phi_i == 0) continue;
          for (unsigned j = 0; j < n; ++j) {
            const unsigned cj = fe_.system_to_component_index(j).first;
            matrix(i, j) += phi_i * stiffness[ci][cj] * face_values_.shape_value(j, q) * w;
          }
        }
      });
}

void BendingProblem::after_assembly() {
  if (settings_.load_patch) return;  // before_assembly set the patches' forces on every rank
  for (auto& c : cylinders_) {
    for (int d = 0; d < 2; ++d)
      c.force_on_specimen_N_per_m[d] =
          Utilities::MPI::sum(c.force_on_specimen_N_per_m[d], mpi_communicator_);
    c.contact_x_min_m = Utilities::MPI::min(c.contact_x_min_m, mpi_communicator_);
    c.contact_x_max_m = Utilities::MPI::max(c.contact_x_max_m, mpi_communicator_);
    if (std::getenv("CERMET_FE_DEBUG") && is_root())
      std::fprintf(
          stderr,
          "    %s: active %g, min gap %.3e um, regularise %d, F = (%.4e, %.4e), x = [%.3f, %.3f]\n",
          c.name.c_str(), c.active_points, c.min_gap_m * 1e6, int(c.regularise),
          c.force_on_specimen_N_per_m[0], c.force_on_specimen_N_per_m[1], c.contact_x_min_m * 1e6,
          c.contact_x_max_m * 1e6);
  }
}

std::string BendingProblem::describe_state(double) const {
  std::ostringstream os;
  os << std::setprecision(4)
     << "alpha = " << settings_.fixture.bending_angle_rad(deflection_m_) * 180 / M_PI
     << " deg, F = " << mandrel_force() << " N/m, plastic area " << 100.0 * plastic_area_fraction()
     << " %";
  return os.str();
}

// For a homogeneous specimen: the mid-span deflection of the neutral axis relative to the
// neutral axis above the supports against Timoshenko's beam, δ = FL³/(4E'bh³) + FL/(4κGbh),
// κ = 5/6, and the bottom-fibre stress at quarter span against 3FL/(4bh²).
nlohmann::json BendingProblem::beam_theory_check(const StressField& field, double F) const {
  const double L = settings_.fixture.span_m, h = map_.height_m(), xm = mid_x_m_;
  const std::vector<Point2> points = {{xm, 0.5 * h},           {xm - 0.5 * L, 0.5 * h},
                                      {xm + 0.5 * L, 0.5 * h}, {xm - 0.25 * L, 0.0},
                                      {xm + 0.25 * L, 0.0},    {xm, 0.0}};
  const auto s = field.sample(is_root() ? points : std::vector<Point2>{});
  nlohmann::json j;
  if (!is_root()) return j;
  const double deflection =
      -(s[0].displacement_m[1] - 0.5 * (s[1].displacement_m[1] + s[2].displacement_m[1]));
  const double quarter = 0.5 * (s[3].stress[0] + s[4].stress[0]);
  j["neutral_axis_deflection_um"] = deflection * 1e6;
  j["quarter_span_bottom_stress_MPa"] = quarter * 1e-6;
  j["midspan_bottom_stress_MPa"] = s[5].stress[0] * 1e-6;
  j["beam_theory_quarter_span_stress_MPa"] = 3.0 * F * L / (4.0 * h * h) * 1e-6;
  j["beam_theory_midspan_stress_MPa"] = 3.0 * F * L / (2.0 * h * h) * 1e-6;
  bool homogeneous = true;
  for (std::size_t k = 1; k < map_.size(); ++k)
    homogeneous &= map_.phase[k] == map_.phase[0] && map_.tic_fraction[k] == map_.tic_fraction[0] &&
                   map_.nano_fraction[k] == map_.nano_fraction[0];
  const auto m = law_.at_pixel(map_, 0);
  if (homogeneous && m) {
    const double nu = m->poisson_ratio, G = m->shear_modulus_Pa();
    const double E = settings_.specimen.plane == scene::PlaneModel::PlaneStrain
                         ? m->youngs_modulus_Pa / (1.0 - nu * nu)
                         : m->youngs_modulus_Pa;
    const double kappa = 5.0 / 6.0;
    const double timoshenko = F * L * L * L / (4.0 * E * h * h * h) + F * L / (4.0 * kappa * G * h);
    j["timoshenko_deflection_um"] = timoshenko * 1e6;
    j["deflection_ratio_fe_to_timoshenko"] = deflection / timoshenko;
    j["quarter_span_stress_ratio_fe_to_beam"] = quarter / (3.0 * F * L / (4.0 * h * h));
  }
  return j;
}

nlohmann::json BendingProblem::run(const std::filesystem::path& dir) {
  setup();
  StressField field(*this);
  std::vector<double> targets;
  for (int k = 1; k <= settings_.load_steps; ++k)
    targets.push_back(double(k) / settings_.load_steps);
  curve_.push_back({0, 0, 0, 0, 0, 0});
  unsigned written = 0;
  follow_load_path(targets, [&](double, int target) {
    curve_.push_back(
        {deflection_m_, settings_.fixture.bending_angle_rad(deflection_m_) * 180 / M_PI,
         mandrel_force(), support_reaction(),
         static_cast<int>(newton_records_.back().residuals.size()) - 1, plastic_area_fraction()});
    const bool last = target == static_cast<int>(targets.size()) - 1;
    if (!dir.empty() && settings_.output_fields && target >= 0 &&
        (last || (settings_.output_every > 0 && (target + 1) % settings_.output_every == 0))) {
      Timer t;
      field.update();
      field.write(dir, "bending", written++, curve_.back().angle_deg);
      timings_.output_s += t.wall_time();
    }
  });

  Timer t;
  field.update();
  nlohmann::json j;
  const double F = mandrel_force();
  const double sigma_t = law_.binder.tensile_strength_Pa();
  const double sigma_f = settings_.fixture.flexural_stress_Pa(F, map_.height_m());
  j["discretisation"] = describe_discretisation();
  j["final"] = {{"deflection_um", deflection_m_ * 1e6},
                {"bending_angle_deg", curve_.back().angle_deg},
                {"force_N_per_m", F},
                {"support_reaction_N_per_m", support_reaction()},
                {"flexural_stress_MPa", sigma_f * 1e-6},
                {"normalized_stress", sigma_f / sigma_t},
                {"plastic_area_fraction", plastic_area_fraction()},
                {"max_eq_plastic_strain", max_eq_plastic_strain()}};
  nlohmann::json contacts = nlohmann::json::array();
  for (const auto& c : cylinders_)
    contacts.push_back({{"name", c.name},
                        {"centre_um", {c.centre[0] * 1e6, c.centre[1] * 1e6}},
                        {"force_on_specimen_N_per_m",
                         {c.force_on_specimen_N_per_m[0], c.force_on_specimen_N_per_m[1]}},
                        {"contact_width_um", c.contact_x_max_m >= c.contact_x_min_m
                                                 ? (c.contact_x_max_m - c.contact_x_min_m) * 1e6
                                                 : 0.0},
                        {"max_penetration_um", std::max(0.0, -c.min_gap_m) * 1e6}});
  j["contacts"] = contacts;
  j["contact_penalty_Pa_per_m"] = penalty_Pa_per_m_;
  j["beam_theory"] = beam_theory_check(field, F);
  j["beam_theory"] = nlohmann::json::parse(
      Utilities::MPI::broadcast(mpi_communicator_, j["beam_theory"].dump(), 0));
  j["postprocess"] =
      postprocess(*this, field, dir, "", {"bending_angle_deg", curve_.back().angle_deg});
  timings_.postprocess_s += t.wall_time();
  if (!dir.empty()) j["fields"] = field.finish(dir, "bending");

  nlohmann::json curve = nlohmann::json::array();
  for (const auto& p : curve_) {
    const double sf = settings_.fixture.flexural_stress_Pa(p.force_N_per_m, map_.height_m());
    curve.push_back({{"deflection_um", p.deflection_m * 1e6},
                     {"bending_angle_deg", p.angle_deg},
                     {"force_N_per_m", p.force_N_per_m},
                     {"normalized_stress", sf / sigma_t}});
  }
  j["load_curve"] = curve;
  if (!dir.empty() && is_root()) {
    std::ofstream csv(dir / "load_curve.csv");
    csv << std::setprecision(12)
        << "step,deflection_um,bending_angle_deg,force_N_per_m,flexural_stress_MPa,"
           "normalized_stress,support_reaction_N_per_m,newton_iterations,plastic_area_fraction\n";
    for (std::size_t k = 0; k < curve_.size(); ++k) {
      const auto& p = curve_[k];
      const double sf = settings_.fixture.flexural_stress_Pa(p.force_N_per_m, map_.height_m());
      csv << k << ',' << p.deflection_m * 1e6 << ',' << p.angle_deg << ',' << p.force_N_per_m << ','
          << sf * 1e-6 << ',' << sf / sigma_t << ',' << p.support_reaction_N_per_m << ','
          << p.newton_iterations << ',' << p.plastic_area_fraction << '\n';
    }
    io::check_written(csv, dir / "load_curve.csv");
  }
  j["newton"] = describe_newton();
  j["timings"] = timings_.to_json();
  return j;
}

nlohmann::json run_bending(const Settings& s, const mixture::MaterialLaw& law,
                           const mixture::PhaseMap& map, const RunContext& context) {
  BendingProblem problem(s, map, law, context);
  return problem.run(context.output_dir);
}

}  // namespace cermet::fe
