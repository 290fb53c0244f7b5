#pragma once
// The elasto-plastic core shared by the RVE (problem A) and the bending (problem B) programs:
// a pixel-aligned distributed mesh of the phase map, Q(k) displacement elements, the material of
// every quadrature point from the map, small-strain J2 plasticity through the shared return map
// (material_point.hpp), a Newton iteration per load increment with the consistent tangent, and
// the load path with cut-back and retry. The problems derive from it and fill in the loading
// (macro strain and periodicity, or contact with rigid cylinders) through a few hooks.
//
// Structure after the deal.II tutorials step-18 (history per quadrature point), step-40
// (distributed mesh, Trilinos AMG-CG) and step-42 (Newton for plasticity).
#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/quadrature_point_data.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

class Epetra_MultiVector;

#include <functional>
#include <memory>

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/fe/fe_run.hpp"
#include "cermet/io/progress.hpp"
#include "settings.h"

namespace cermet::fe {

/// The pixels of the map that the mesh covers.
struct PixelWindow {
  int ix0 = 0, iy0 = 0, nx = 0, ny = 0;
};

/// History and material of one quadrature point (step-18's PointHistory).
struct QuadraturePointData {
  PointMaterial material;
  PointState committed;  ///< at the last converged load step
  PointState current;    ///< at the current Newton iterate
  Mandel4 stress{};      ///< at the current Newton iterate
  mixture::Phase phase = mixture::Phase::Binder;
  float tic_fraction = 0;
  bool yielded = false;  ///< in the current increment
};

/// The cost of the linear algebra: what one load increment (or the whole run) spent.
struct LinearAlgebraCost {
  double assembly_s = 0;          ///< tangent and residual assembly (line-search trials included)
  double preconditioner_s = 0;    ///< AMG hierarchy builds or direct factorisations
  double solve_s = 0;             ///< Krylov iterations or triangular solves
  int assemblies = 0, preconditioner_builds = 0, linear_solves = 0, linear_iterations = 0;
  int max_linear_iterations = 0;  ///< of one solve
  void add(const LinearAlgebraCost& other);
  nlohmann::json to_json() const;
};

/// One load increment's Newton history (the residual ratios show the convergence order).
struct NewtonRecord {
  double load_from = 0, load_to = 0;
  std::vector<double> residuals;  ///< scaled residual before each update
  std::vector<double> forcing;    ///< relative linear tolerance η of each update
  int linear_iterations = 0;
  LinearAlgebraCost cost;
  bool converged = false;
  std::string failure;
};

struct Timings {
  double setup_s = 0, postprocess_s = 0, output_s = 0;
  LinearAlgebraCost linear_algebra;
  int newton_iterations = 0, load_increments = 0, cutbacks = 0;
  nlohmann::json to_json() const;
};

/// Mandel basis of the in-plane macro strains: E_xx, E_yy and the shear with ε_xy = ε_yx = 1.
inline const std::array<Mandel4, 3>& macro_basis() {
  static const std::array<Mandel4, 3> basis = {Mandel4{1, 0, 0, 0}, Mandel4{0, 1, 0, 0},
                                               Mandel4{0, 0, 0, kSqrt2}};
  return basis;
}

class ElastoplasticProblem {
 public:
  static constexpr int dim = 2;
  using Triangulation = dealii::parallel::distributed::Triangulation<dim>;
  using Vector = dealii::TrilinosWrappers::MPI::Vector;
  using CellIterator = typename dealii::Triangulation<dim>::cell_iterator;

  ElastoplasticProblem(const Settings& settings, const mixture::PhaseMap& map,
                       const mixture::MaterialLaw& law, PixelWindow window, bool periodic,
                       std::string label, const RunContext& context);
  virtual ~ElastoplasticProblem();

  // What the post-processing reads.
  const Settings& settings() const { return settings_; }
  const mixture::PhaseMap& map() const { return map_; }
  const mixture::MaterialLaw& law() const { return law_; }
  const Triangulation& triangulation() const { return triangulation_; }
  const dealii::DoFHandler<dim>& dof_handler() const { return dof_handler_; }
  const dealii::Mapping<dim>& mapping() const { return mapping_; }
  const dealii::Quadrature<dim>& quadrature() const { return quadrature_; }
  const Vector& solution() const { return solution_; }
  /// Displacement including the macro part Ē·x (RVE); ghosted.
  Vector total_displacement() const;
  std::vector<std::shared_ptr<const QuadraturePointData>> point_data(
      const CellIterator& cell) const;
  /// The macro strain added to every point's strain (zero outside the RVE).
  virtual Mandel4 macro_strain() const { return {}; }
  MPI_Comm mpi_communicator() const { return mpi_communicator_; }
  bool is_root() const { return rank_ == 0; }
  const std::string& label() const { return label_; }
  const RunContext& context() const { return context_; }
  const std::vector<NewtonRecord>& newton_records() const { return newton_records_; }
  const Timings& timings() const { return timings_; }
  Timings& timings() { return timings_; }
  double cell_size_m() const { return cell_size_m_; }
  std::array<double, 4> domain_m() const { return {x0_m_, y0_m_, x1_m_, y1_m_}; }
  PixelWindow window() const { return window_; }
  dealii::types::global_dof_index n_dofs() const { return dof_handler_.n_dofs(); }
  /// Fraction of the area whose equivalent plastic strain is positive (collective).
  double plastic_area_fraction() const;
  /// Largest equivalent plastic strain (collective).
  double max_eq_plastic_strain() const;
  /// Mesh facts and the Newton statistics for summary.json.
  nlohmann::json describe_discretisation() const;
  nlohmann::json describe_newton() const;

 protected:
  /// Mesh, degrees of freedom, constraints and material per quadrature point.
  void setup();
  /// Follows the load factors `targets` (increasing, the last usually 1) with Newton per
  /// increment, halving an increment that fails (at most fe.max_cutbacks times in a row) and
  /// growing it back after success. `on_converged(load, target_index)` is called after every
  /// converged increment with the index of the target reached, or −1 for an intermediate load.
  /// Throws io::NumericalError when an increment cannot be made to converge.
  void follow_load_path(const std::vector<double>& targets,
                        const std::function<void(double, int)>& on_converged);
  /// Newton for one load increment from the current (predicted) state; true if converged.
  bool newton(double load);
  void assemble_system();
  /// Builds the preconditioner (AMG) or factorisation (direct) for the current matrix, unless
  /// the AMG of an earlier matrix still works (LinearSettings::amg_rebuild_factor).
  void prepare_linear_solver();
  /// Solves K x = b to the relative tolerance; returns the iterations. A reused AMG that fails
  /// to converge is rebuilt and the solve repeated once.
  unsigned solve_linear(const Vector& b, Vector& x, double relative_tolerance);
  /// The relative tolerance of the next Newton correction (Eisenstat–Walker choice 2 or fixed):
  /// `rho` the scaled residual now, `previous_rho` and `previous_eta` of the last iteration
  /// (0 at the first).
  double forcing_term(double rho, double previous_rho, double previous_eta) const;
  /// Merit of the current iterate for the line search: |r| and the macro residual (same units).
  double merit() const;
  /// Pins the displacement components in `components` at the mesh vertex nearest to `point`
  /// (for the rigid-body modes); every rank that sees the vertex adds the same constraint.
  void pin_vertex(dealii::AffineConstraints<double>& constraints, const dealii::Point<dim>& point,
                  const std::vector<unsigned>& components) const;
  /// Line on stderr (rank 0, unless quiet).
  void progress(double fraction, const std::string& text) const;
  /// One progress line for the whole run (its elapsed time and ETA count from the first step).
  mutable std::unique_ptr<io::Progress> progress_line_;

  // ---- Hooks of the problems ----
  /// Sets the load factor (macro strain, mandrel position).
  virtual void set_load(double load) = 0;
  virtual void make_problem_constraints(dealii::AffineConstraints<double>&) {}
  virtual void before_assembly() {}
  /// Boundary terms of one locally owned cell (contact): adds to the tangent, to the right-hand
  /// side (= −residual) and to the force scale.
  virtual void assemble_boundary_terms(
      const typename dealii::DoFHandler<dim>::active_cell_iterator&,
      const dealii::Vector<double>& /*local_u*/, dealii::FullMatrix<double>& /*matrix*/,
      dealii::Vector<double>& /*rhs*/, dealii::Vector<double>& /*scale*/) {}
  /// Couplings beyond the cells' (the load patches join all DoFs under them): entries of
  /// locally owned rows.
  virtual void add_problem_couplings(dealii::DynamicSparsityPattern&) {}
  /// Terms that are not a sum over cells (the load patches' rank-one stiffness), added to owned
  /// rows of the matrix, the right-hand side and the force scale before they are compressed.
  virtual void assemble_global_terms() {}
  virtual void after_assembly() {}
  /// Scaled residual of extra (macro) equations, 0 if none.
  virtual double extra_residual() const { return 0; }
  /// Absolute residual of the extra equations in the units of |r|, for the merit.
  virtual double extra_residual_norm() const { return 0; }
  /// False while the iterate must not be accepted, whatever its residual (regularised contact).
  virtual bool iterate_admissible() const { return true; }
  /// Computes the Newton correction of the displacement (constraints distributed); the default
  /// solves K du = −r. Problems with extra unknowns compute theirs too (see apply_extra_update).
  virtual void compute_newton_update(double linear_tolerance, Vector& update);
  /// Sets the extra unknowns to their value at the start of the line search + alpha × update.
  virtual void apply_extra_update(double /*alpha*/) {}
  virtual void save_converged_state() {}
  virtual void restore_converged_state() {}
  /// Predictor of extra unknowns: x ← x_c + factor·(x_c − x_prev).
  virtual void extrapolate_extra_unknowns(double /*factor*/) {}
  /// Text of a converged state for the progress line (e.g. "alpha = 1.2 deg, F = ...").
  virtual std::string describe_state(double load) const;

  const Settings& settings_;
  const mixture::PhaseMap& map_;
  const mixture::MaterialLaw& law_;
  const MaterialField material_field_;
  const PixelWindow window_;
  const bool periodic_;
  const std::string label_;
  const RunContext context_;
  MPI_Comm mpi_communicator_;
  const unsigned rank_;
  double cell_size_m_ = 0;
  double x0_m_ = 0, y0_m_ = 0, x1_m_ = 0, y1_m_ = 0;
  int cells_x_ = 0, cells_y_ = 0;

  Triangulation triangulation_;
  dealii::FESystem<dim> fe_;
  dealii::DoFHandler<dim> dof_handler_;
  dealii::MappingQ<dim> mapping_;
  dealii::QGauss<dim> quadrature_;
  dealii::IndexSet locally_owned_dofs_, locally_relevant_dofs_;
  dealii::AffineConstraints<double> constraints_;
  dealii::TrilinosWrappers::SparseMatrix system_matrix_;
  Vector system_rhs_;   ///< −residual (owned)
  Vector force_scale_;  ///< Σ |contributions| per DoF: the scale of the residual (owned)
  Vector solution_;     ///< ghosted
  Vector converged_solution_, previous_solution_;  ///< owned
  std::vector<std::vector<bool>> constant_modes_;
  dealii::CellDataStorage<CellIterator, QuadraturePointData> qp_data_;

  // Macro coupling of a periodic problem: B_j = ∫ B̄ᵀ C E_j, D_jk = ∫ E_j C E_k,
  // g_j = ∫ σ : E_j, ∫ σ and ∫ |σ| over the cell area.
  std::array<Vector, 3> macro_coupling_;
  dealii::FullMatrix<double> macro_stiffness_{3, 3};
  std::array<double, 3> macro_stress_{};
  Mandel4 stress_integral_{};
  double stress_magnitude_integral_ = 0, area_ = 0;

  bool use_direct_ = false;  ///< the resolved fe.linear_solver
  std::unique_ptr<dealii::TrilinosWrappers::PreconditionAMG> amg_;
  /// The AMG near-null space (translations and rotation, owned rows); ML keeps a pointer to it.
  std::unique_ptr<Epetra_MultiVector> near_null_space_;
  /// Iterations per decade of residual reduction of the first solve after the last AMG build;
  /// 0 when the hierarchy must be (re)built before the next solve.
  double amg_iterations_per_decade_ = 0;
  bool amg_fresh_ = false;  ///< no solve has used the current hierarchy yet
  dealii::SolverControl direct_control_;
  std::unique_ptr<dealii::TrilinosWrappers::SolverDirect> direct_;

  std::vector<Mandel4>
      strain_operators_;  ///< B̄_i(x_q) (Mandel), index i·n_q + q; same in every cell
  std::vector<double> JxW_;

  std::vector<NewtonRecord> newton_records_;
  Timings timings_;
  LinearAlgebraCost increment_cost_;  ///< of the load increment in progress

 private:
  void make_grid();
  void setup_dofs();
  void setup_quadrature_point_data();
  void commit_history();
  void build_amg();
  /// Translations and the in-plane rotation about the domain centre at every owned DoF, in the
  /// order of the matrix rows.
  void make_near_null_space();
  /// Strain operators B̄_i(x_q) (Mandel) of all shape functions at all quadrature points; with
  /// B-bar the dilatation is replaced by its L2 projection onto P(k−1) on the cell.
  void strain_operators(const dealii::FEValues<dim>& fe_values, std::vector<Mandel4>& B) const;
};

}  // namespace cermet::fe
