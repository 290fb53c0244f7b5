#include "elastoplastic.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <map>
#include <sstream>

#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include "cermet/io/errors.hpp"
#include "cermet/io/progress.hpp"

namespace cermet::fe {

using namespace dealii;

namespace {
constexpr int kMaxLineSearchSteps = 6;  // α down to 1/64
}

// ------------------------------------------------------------------------ ParallelSession ----

struct ParallelSession::Impl {
  Impl(int& argc, char**& argv, unsigned threads) : mpi(argc, argv, threads) {}
  Utilities::MPI::MPI_InitFinalize mpi;
};

ParallelSession::ParallelSession(int& argc, char**& argv, unsigned max_threads)
    : impl_(std::make_unique<Impl>(argc, argv, max_threads)) {}
ParallelSession::~ParallelSession() = default;
unsigned ParallelSession::rank() { return Utilities::MPI::this_mpi_process(MPI_COMM_WORLD); }
unsigned ParallelSession::size() { return Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD); }
void ParallelSession::set_threads(unsigned n) { MultithreadInfo::set_thread_limit(n); }
std::string ParallelSession::broadcast(const std::string& text) {
  return Utilities::MPI::broadcast(MPI_COMM_WORLD, text, 0);
}
void ParallelSession::barrier() { MPI_Barrier(MPI_COMM_WORLD); }
bool ParallelSession::any(bool flag) {
  return Utilities::MPI::max(flag ? 1 : 0, MPI_COMM_WORLD) > 0;
}

// -------------------------------------------------------------------------------- Timings ----

void LinearAlgebraCost::add(const LinearAlgebraCost& o) {
  assembly_s += o.assembly_s;
  preconditioner_s += o.preconditioner_s;
  solve_s += o.solve_s;
  assemblies += o.assemblies;
  preconditioner_builds += o.preconditioner_builds;
  linear_solves += o.linear_solves;
  linear_iterations += o.linear_iterations;
  max_linear_iterations = std::max(max_linear_iterations, o.max_linear_iterations);
}

nlohmann::json LinearAlgebraCost::to_json() const {
  return {{"assembly_s", assembly_s},
          {"preconditioner_s", preconditioner_s},
          {"solve_s", solve_s},
          {"assemblies", assemblies},
          {"preconditioner_builds", preconditioner_builds},
          {"linear_solves", linear_solves},
          {"linear_iterations", linear_iterations},
          {"max_linear_iterations_per_solve", max_linear_iterations},
          {"mean_linear_iterations_per_solve",
           linear_solves > 0 ? double(linear_iterations) / linear_solves : 0.0}};
}

nlohmann::json Timings::to_json() const {
  nlohmann::json j = linear_algebra.to_json();
  j["setup_s"] = setup_s;
  j["postprocess_s"] = postprocess_s;
  j["output_s"] = output_s;
  j["newton_iterations"] = newton_iterations;
  j["load_increments"] = load_increments;
  j["cutbacks"] = cutbacks;
  return j;
}

// ------------------------------------------------------------------- ElastoplasticProblem ----

ElastoplasticProblem::ElastoplasticProblem(const Settings& settings, const mixture::PhaseMap& map,
                                           const mixture::MaterialLaw& law, PixelWindow window,
                                           bool periodic, std::string label,
                                           const RunContext& context)
    : settings_(settings),
      map_(map),
      law_(law),
      material_field_(map, law, settings.plasticity),
      window_(window),
      periodic_(periodic),
      label_(std::move(label)),
      context_(context),
      mpi_communicator_(MPI_COMM_WORLD),
      rank_(Utilities::MPI::this_mpi_process(MPI_COMM_WORLD)),
      triangulation_(MPI_COMM_WORLD),
      fe_(FE_Q<dim>(settings.degree), dim),
      dof_handler_(triangulation_),
      mapping_(1),
      quadrature_(settings.degree + 1) {}

ElastoplasticProblem::~ElastoplasticProblem() {
  qp_data_.clear();
  dof_handler_.clear();
}

// The mesh is a uniform grid whose cell edges lie on pixel edges: cells of 2^k × 2^k pixels for
// negative refinement, 2^r × 2^r cells per pixel for positive. The coarse mesh (the p4est trees)
// takes the largest power-of-two blocks of cells that tile the window, so that it stays small
// when the map is large.
void ElastoplasticProblem::make_grid() {
  const double h = map_.pixel_size_m;
  const int r = settings_.refinement;
  if (r < 0) {
    const int block = 1 << (-r);
    if (window_.nx % block != 0 || window_.ny % block != 0)
      throw io::InputError(
          io::input_message(settings_.origin, "fe.refinement",
                            "a cell of " + std::to_string(block) + "x" + std::to_string(block) +
                                " pixels does not tile the " + std::to_string(window_.nx) + "x" +
                                std::to_string(window_.ny) + "-pixel mesh window",
                            "a refinement whose block divides the window"));
    cells_x_ = window_.nx / block;
    cells_y_ = window_.ny / block;
  } else {
    cells_x_ = window_.nx << r;
    cells_y_ = window_.ny << r;
  }
  cell_size_m_ = h * std::ldexp(1.0, -r);
  x0_m_ = window_.ix0 * h;
  y0_m_ = window_.iy0 * h;
  x1_m_ = (window_.ix0 + window_.nx) * h;
  y1_m_ = (window_.iy0 + window_.ny) * h;

  int levels = 0;
  while (levels < 8 && (cells_x_ >> (levels + 1)) >= 2 && (cells_y_ >> (levels + 1)) >= 2 &&
         (cells_x_ % (2 << levels)) == 0 && (cells_y_ % (2 << levels)) == 0)
    ++levels;
  const std::vector<unsigned> repetitions = {static_cast<unsigned>(cells_x_ >> levels),
                                             static_cast<unsigned>(cells_y_ >> levels)};
  GridGenerator::subdivided_hyper_rectangle(triangulation_, repetitions, Point<dim>(x0_m_, y0_m_),
                                            Point<dim>(x1_m_, y1_m_), /*colorize=*/true);
  if (periodic_) {
    // Periodic faces are registered with p4est before refinement, so that ghost cells across
    // the periodic boundary exist on every rank (step-45).
    std::vector<GridTools::PeriodicFacePair<typename dealii::Triangulation<dim>::cell_iterator>>
        faces;
    GridTools::collect_periodic_faces(triangulation_, 0, 1, 0, faces);
    GridTools::collect_periodic_faces(triangulation_, 2, 3, 1, faces);
    triangulation_.add_periodicity(faces);
  }
  triangulation_.refine_global(levels);
}

void ElastoplasticProblem::setup_dofs() {
  dof_handler_.distribute_dofs(fe_);
  locally_owned_dofs_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_dofs_);

  constraints_.clear();
  constraints_.reinit(locally_relevant_dofs_);
  if (periodic_) {
    DoFTools::make_periodicity_constraints(dof_handler_, 0, 1, 0, constraints_);
    DoFTools::make_periodicity_constraints(dof_handler_, 2, 3, 1, constraints_);
  }
  make_problem_constraints(constraints_);
  constraints_.close();

  DynamicSparsityPattern dsp(locally_relevant_dofs_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  add_problem_couplings(dsp);
  SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_dofs_, mpi_communicator_,
                                             locally_relevant_dofs_);
  system_matrix_.reinit(locally_owned_dofs_, locally_owned_dofs_, dsp, mpi_communicator_);

  system_rhs_.reinit(locally_owned_dofs_, mpi_communicator_);
  force_scale_.reinit(locally_owned_dofs_, mpi_communicator_);
  converged_solution_.reinit(locally_owned_dofs_, mpi_communicator_);
  previous_solution_.reinit(locally_owned_dofs_, mpi_communicator_);
  solution_.reinit(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  if (periodic_)
    for (auto& b : macro_coupling_) b.reinit(locally_owned_dofs_, mpi_communicator_);

  const auto& ls = settings_.linear;
  use_direct_ = ls.solver == LinearSolver::Direct ||
                (ls.solver == LinearSolver::Auto && dof_handler_.n_dofs() <= ls.direct_max_dofs &&
                 Utilities::MPI::n_mpi_processes(mpi_communicator_) == 1);
  // AMG needs the rigid-body modes (the near null space) of the elasticity operator.
  DoFTools::extract_constant_modes(dof_handler_, ComponentMask(dim, true), constant_modes_);
  if (!use_direct_) make_near_null_space();
}

// Smoothed-aggregation AMG interpolates the near-null space exactly on every level; for plane
// elasticity that is the two translations and the in-plane rotation (-y, x). Without the
// rotation the coarse spaces miss the bending modes of a slender specimen, which CG then has to
// resolve itself (docs/theory/fe-newton.md §3). Coordinates are taken about the domain centre
// and scaled by the domain size so that the three vectors are of comparable size.
void ElastoplasticProblem::make_near_null_space() {
  const Epetra_Map& rows = system_matrix_.trilinos_matrix().DomainMap();
  // A periodic cell has no rigid rotation (the periodicity constraints forbid it): translations
  // only there.
  const int n_modes = settings_.linear.amg_rotation_mode && !periodic_ ? 3 : 2;
  near_null_space_ = std::make_unique<Epetra_MultiVector>(rows, n_modes);
  std::map<types::global_dof_index, Point<dim>> support;
  DoFTools::map_dofs_to_support_points(mapping_, dof_handler_, support);
  const double cx = 0.5 * (x0_m_ + x1_m_), cy = 0.5 * (y0_m_ + y1_m_);
  const double scale = 1.0 / std::max(x1_m_ - x0_m_, y1_m_ - y0_m_);
  for (int row = 0; row < rows.NumMyElements(); ++row) {
    const types::global_dof_index dof = rows.GID64(row);
    const auto local = locally_owned_dofs_.index_within_set(dof);
    const bool is_x = constant_modes_[0][local];
    const auto point = support.find(dof);
    AssertThrow(point != support.end(), ExcInternalError());
    const double x = (point->second[0] - cx) * scale, y = (point->second[1] - cy) * scale;
    (*near_null_space_)[0][row] = is_x ? 1.0 : 0.0;
    (*near_null_space_)[1][row] = is_x ? 0.0 : 1.0;
    if (n_modes == 3) (*near_null_space_)[2][row] = is_x ? -y : x;
  }
}

void ElastoplasticProblem::setup_quadrature_point_data() {
  // Every cell of the pixel-aligned grid is a translate of every other: the strain operators
  // B̄_i(x_q) and the weights are the same in all cells, so they are computed once.
  {
    FEValues<dim> reference(mapping_, fe_, quadrature_,
                            update_gradients | update_quadrature_points | update_JxW_values);
    reference.reinit(dof_handler_.begin_active());
    strain_operators_.resize(fe_.n_dofs_per_cell() * quadrature_.size());
    strain_operators(reference, strain_operators_);
    JxW_ = reference.get_JxW_values();
  }
  FEValues<dim> fe_values(mapping_, fe_, quadrature_, update_quadrature_points);
  for (const auto& cell : triangulation_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    qp_data_.initialize(cell, quadrature_.size());
    fe_values.reinit(cell);
    const auto data = qp_data_.get_data(cell);
    for (unsigned q = 0; q < quadrature_.size(); ++q) {
      const Point<dim>& x = fe_values.quadrature_point(q);
      const auto p = material_field_.at(x[0], x[1]);
      data[q]->material = p.material;
      data[q]->phase = p.phase;
      data[q]->tic_fraction = p.tic_fraction;
    }
  }
}

void ElastoplasticProblem::setup() {
  Timer timer;
  make_grid();
  setup_dofs();
  setup_quadrature_point_data();
  timings_.setup_s += timer.wall_time();
  if (!context_.quiet && is_root())
    std::fprintf(
        stderr,
        "cermet-fe: %s: %u cells of %.4g um (%d x %d), Q%d, %s, %s, %lu DoFs on %u rank(s), %s\n",
        label_.c_str(), triangulation_.n_global_active_cells(), cell_size_m_ * 1e6, cells_x_,
        cells_y_, settings_.degree, scene::to_string(settings_.specimen.plane),
        settings_.bbar ? "B-bar" : "standard dilatation",
        static_cast<unsigned long>(dof_handler_.n_dofs()),
        Utilities::MPI::n_mpi_processes(mpi_communicator_),
        use_direct_ ? "direct solver" : "AMG-CG");
}

void ElastoplasticProblem::pin_vertex(AffineConstraints<double>& constraints,
                                      const Point<dim>& point,
                                      const std::vector<unsigned>& components) const {
  // The mesh is a uniform grid: the nearest vertex follows from the coordinates alone, so every
  // rank agrees on it without communication.
  const double h = cell_size_m_;
  const Point<dim> vertex(x0_m_ + std::round((point[0] - x0_m_) / h) * h,
                          y0_m_ + std::round((point[1] - y0_m_) / h) * h);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (cell->is_artificial()) continue;
    for (const unsigned v : cell->vertex_indices()) {
      if (cell->vertex(v).distance(vertex) > 1e-6 * h) continue;
      for (const unsigned c : components) {
        const auto dof = cell->vertex_dof_index(v, c);
        if (!constraints.is_constrained(dof)) constraints.add_line(dof);
      }
    }
  }
}

void ElastoplasticProblem::strain_operators(const FEValues<dim>& fe_values,
                                            std::vector<Mandel4>& B) const {
  const unsigned n = fe_.n_dofs_per_cell(), nq = quadrature_.size();
  std::vector<double> divergence(n * nq);
  for (unsigned i = 0; i < n; ++i) {
    const unsigned c = fe_.system_to_component_index(i).first;
    for (unsigned q = 0; q < nq; ++q) {
      const Tensor<1, dim> g = fe_values.shape_grad_component(i, q, c);
      Mandel4 b{};
      b[c] = g[c];
      b[3] = g[1 - c] / kSqrt2;  // √2·ε_xy with ε_xy = ½ ∂_other u_c
      B[i * nq + q] = b;
      divergence[i * nq + q] = g[c];
    }
  }
  if (!settings_.bbar) return;

  // B-bar (Hughes 1980; Q2/P1 for k = 2): replace the dilatation θ_i by its L2 projection onto
  // the complete polynomials of degree k−1 on the cell. The correction enters xx, yy and zz
  // (3D volumetric strain), which is why plane strain carries ε_zz.
  const int k = settings_.degree - 1;
  const Point<dim> centre = fe_values.get_cell()->center();
  const double scale = 1.0 / cell_size_m_;
  std::vector<std::array<int, 2>> powers;
  for (int total = 0; total <= k; ++total)
    for (int px = total; px >= 0; --px) powers.push_back({px, total - px});
  const unsigned np = powers.size();
  FullMatrix<double> mass(np, np), inverse(np, np);
  FullMatrix<double> moments(n, np);
  std::vector<double> p(np * nq);
  for (unsigned q = 0; q < nq; ++q) {
    const Point<dim>& x = fe_values.quadrature_point(q);
    const double xi = (x[0] - centre[0]) * scale, eta = (x[1] - centre[1]) * scale;
    for (unsigned a = 0; a < np; ++a)
      p[a * nq + q] = std::pow(xi, powers[a][0]) * std::pow(eta, powers[a][1]);
    const double w = fe_values.JxW(q);
    for (unsigned a = 0; a < np; ++a) {
      for (unsigned b = 0; b < np; ++b) mass(a, b) += p[a * nq + q] * p[b * nq + q] * w;
      for (unsigned i = 0; i < n; ++i) moments(i, a) += p[a * nq + q] * divergence[i * nq + q] * w;
    }
  }
  inverse.invert(mass);
  std::vector<double> coefficients(np);
  for (unsigned i = 0; i < n; ++i) {
    for (unsigned a = 0; a < np; ++a) {
      coefficients[a] = 0;
      for (unsigned b = 0; b < np; ++b) coefficients[a] += inverse(a, b) * moments(i, b);
    }
    for (unsigned q = 0; q < nq; ++q) {
      double projected = 0;
      for (unsigned a = 0; a < np; ++a) projected += coefficients[a] * p[a * nq + q];
      const double correction = (projected - divergence[i * nq + q]) / 3.0;
      for (int d = 0; d < 3; ++d) B[i * nq + q][d] += correction;
    }
  }
}

// The tangent, the residual and (periodic problems) the macro coupling in one cell loop. The
// stress update at each quadrature point starts from the committed history, so an iterate never
// accumulates plastic strain of rejected iterates (the step-42 way).
void ElastoplasticProblem::assemble_system() {
  Timer timer;
  system_matrix_ = 0;
  system_rhs_ = 0;
  force_scale_ = 0;
  if (periodic_) {
    for (auto& b : macro_coupling_) b = 0;
    macro_stiffness_ = 0;
    macro_stress_ = {};
    stress_integral_ = {};
    stress_magnitude_integral_ = 0;
    area_ = 0;
  }
  before_assembly();

  const unsigned n = fe_.n_dofs_per_cell(), nq = quadrature_.size();
  FullMatrix<double> cell_matrix(n, n);
  dealii::Vector<double> cell_rhs(n), cell_scale(n), local_u(n);
  std::array<dealii::Vector<double>, 3> cell_coupling;
  for (auto& c : cell_coupling) c.reinit(n);
  const std::vector<Mandel4>& B = strain_operators_;
  std::vector<Mandel4> CB(n);
  std::vector<types::global_dof_index> dofs(n);
  const Mandel4 macro = macro_strain();
  const auto plane = settings_.specimen.plane;
  const auto& basis = macro_basis();

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    cell->get_dof_values(solution_, local_u);
    cell_matrix = 0;
    cell_rhs = 0;
    cell_scale = 0;
    if (periodic_)
      for (auto& c : cell_coupling) c = 0;
    const auto data = qp_data_.get_data(cell);
    for (unsigned q = 0; q < nq; ++q) {
      Mandel4 strain = macro;
      for (unsigned i = 0; i < n; ++i)
        for (int d = 0; d < 4; ++d) strain[d] += local_u[i] * B[i * nq + q][d];
      QuadraturePointData& point = *data[q];
      const PointResponse response = update_point(point.material, plane, strain, point.committed);
      point.current = response.state;
      point.stress = response.stress;
      point.yielded = response.yielded;

      const double w = JxW_[q];
      for (unsigned i = 0; i < n; ++i) CB[i] = multiply(response.tangent, B[i * nq + q]);
      for (unsigned i = 0; i < n; ++i) {
        const double f = dot(B[i * nq + q], response.stress) * w;
        cell_rhs(i) -= f;
        cell_scale(i) += std::abs(f);
        for (unsigned j = 0; j <= i; ++j) cell_matrix(i, j) += dot(B[i * nq + q], CB[j]) * w;
      }
      if (periodic_) {
        for (unsigned a = 0; a < 3; ++a) {
          const Mandel4 CE = multiply(response.tangent, basis[a]);
          for (unsigned i = 0; i < n; ++i) cell_coupling[a](i) += dot(B[i * nq + q], CE) * w;
          for (unsigned b = 0; b < 3; ++b) macro_stiffness_(a, b) += dot(basis[b], CE) * w;
          macro_stress_[a] += dot(basis[a], response.stress) * w;
        }
        for (int d = 0; d < 4; ++d) stress_integral_[d] += response.stress[d] * w;
        stress_magnitude_integral_ += std::sqrt(dot(response.stress, response.stress)) * w;
        area_ += w;
      }
    }
    for (unsigned i = 0; i < n; ++i)
      for (unsigned j = i + 1; j < n; ++j) cell_matrix(i, j) = cell_matrix(j, i);
    assemble_boundary_terms(cell, local_u, cell_matrix, cell_rhs, cell_scale);

    cell->get_dof_indices(dofs);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix_,
                                            system_rhs_);
    constraints_.distribute_local_to_global(cell_scale, dofs, force_scale_);
    if (periodic_)
      for (unsigned a = 0; a < 3; ++a)
        constraints_.distribute_local_to_global(cell_coupling[a], dofs, macro_coupling_[a]);
  }
  assemble_global_terms();
  system_matrix_.compress(VectorOperation::add);
  system_rhs_.compress(VectorOperation::add);
  force_scale_.compress(VectorOperation::add);
  if (periodic_) {
    for (auto& b : macro_coupling_) b.compress(VectorOperation::add);
    Utilities::MPI::sum(macro_stiffness_, mpi_communicator_, macro_stiffness_);
    for (auto& g : macro_stress_) g = Utilities::MPI::sum(g, mpi_communicator_);
    for (auto& s : stress_integral_) s = Utilities::MPI::sum(s, mpi_communicator_);
    stress_magnitude_integral_ = Utilities::MPI::sum(stress_magnitude_integral_, mpi_communicator_);
    area_ = Utilities::MPI::sum(area_, mpi_communicator_);
  }
  after_assembly();
  increment_cost_.assembly_s += timer.wall_time();
  ++increment_cost_.assemblies;
}

void ElastoplasticProblem::build_amg() {
  Timer timer;
  // Settings of step-42 for vector-valued Q2 elasticity; the near-null space is ours.
  TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = settings_.degree > 1;
  data.smoother_sweeps = settings_.linear.amg_smoother_sweeps;
  data.aggregation_threshold = settings_.linear.amg_aggregation_threshold;
  data.constant_modes = constant_modes_;
  Teuchos::ParameterList parameters;
  std::unique_ptr<Epetra_MultiVector> translations;
  data.set_parameters(parameters, translations, system_matrix_);
  parameters.set("null space: type", "pre-computed");
  parameters.set("null space: dimension", near_null_space_->NumVectors());
  parameters.set("null space: vectors", near_null_space_->Values());
  amg_ = std::make_unique<TrilinosWrappers::PreconditionAMG>();
  amg_->initialize(system_matrix_, parameters);
  amg_fresh_ = true;
  amg_iterations_per_decade_ = 0;
  increment_cost_.preconditioner_s += timer.wall_time();
  ++increment_cost_.preconditioner_builds;
}

void ElastoplasticProblem::prepare_linear_solver() {
  if (use_direct_) {
    Timer timer;
    direct_ = std::make_unique<TrilinosWrappers::SolverDirect>(
        direct_control_, TrilinosWrappers::SolverDirect::AdditionalData(false, "Amesos_Mumps"));
    direct_->initialize(system_matrix_);
    increment_cost_.preconditioner_s += timer.wall_time();
    ++increment_cost_.preconditioner_builds;
  } else if (!amg_ || (!amg_fresh_ && amg_iterations_per_decade_ <= 0)) {
    build_amg();
  }
}

// An AMG hierarchy built for an earlier tangent stays a good preconditioner while the tangent
// changes little (the plastic zone and the contact set grow by a few points per iteration); its
// setup costs as much as ~20 CG iterations. It is kept until a solve needs more than
// fe.amg_rebuild_factor times the iterations per decade that the solve right after its build
// needed, and rebuilt at once (and the solve repeated) if CG fails with it.
unsigned ElastoplasticProblem::solve_linear(const Vector& b, Vector& x, double relative_tolerance) {
  unsigned iterations = 1;
  if (use_direct_) {
    Timer timer;
    direct_->solve(x, b);
    increment_cost_.solve_s += timer.wall_time();
  } else {
    const double decades = std::max(1.0, -std::log10(relative_tolerance));
    const auto cg_solve = [&](int max_iterations) {
      Timer timer;
      SolverControl control(max_iterations, relative_tolerance * b.l2_norm());
      SolverCG<Vector> cg(control);
      x = 0;
      try {
        cg.solve(system_matrix_, x, b, *amg_);
      } catch (...) {
        increment_cost_.solve_s += timer.wall_time();
        increment_cost_.linear_iterations += control.last_step();
        throw;
      }
      increment_cost_.solve_s += timer.wall_time();
      return control.last_step();
    };
    // A reused hierarchy gets the iterations a fresh one would need times the rebuild factor
    // (and a margin of 10); if that is not enough it is rebuilt at once and the solve repeated.
    const bool reused = !amg_fresh_;
    const int full = settings_.linear.max_iterations;
    const int budget =
        reused ? std::min(full, static_cast<int>(std::ceil(settings_.linear.amg_rebuild_factor *
                                                           amg_iterations_per_decade_ * decades)) +
                                    10)
               : full;
    try {
      iterations = cg_solve(budget);
    } catch (const SolverControl::NoConvergence&) {
      if (!reused) throw;
      build_amg();
      iterations = cg_solve(full);
    }
    const double per_decade = iterations / decades;
    if (std::getenv("CERMET_FE_DEBUG") && is_root())
      std::fprintf(stderr,
                   "    CG: %u iterations to %.1e (%s AMG, %.1f per decade, baseline %.1f)\n",
                   iterations, relative_tolerance, amg_fresh_ ? "fresh" : "reused", per_decade,
                   amg_iterations_per_decade_);
    if (amg_fresh_) {
      amg_iterations_per_decade_ = per_decade;
      amg_fresh_ = false;
    } else if (settings_.linear.amg_rebuild_factor <= 1.0 ||
               per_decade > settings_.linear.amg_rebuild_factor * amg_iterations_per_decade_) {
      amg_iterations_per_decade_ = 0;  // rebuild before the next solve
    }
  }
  ++increment_cost_.linear_solves;
  increment_cost_.linear_iterations += iterations;
  increment_cost_.max_linear_iterations =
      std::max(increment_cost_.max_linear_iterations, static_cast<int>(iterations));
  return iterations;
}

void ElastoplasticProblem::compute_newton_update(double linear_tolerance, Vector& update) {
  prepare_linear_solver();
  solve_linear(system_rhs_, update, linear_tolerance);
  constraints_.distribute(update);
}

// Eisenstat & Walker (1996), choice 2: η_k = γ (ρ_k/ρ_{k−1})², γ = 0.9, safeguarded by
// γ η_{k−1}² when that exceeds 0.1 (so that η does not collapse after one lucky step), capped at
// η_max; and never tighter than needed to reach the Newton tolerance from here (0.5·tol/ρ_k),
// which is what stops the oversolving of the last iterations.
double ElastoplasticProblem::forcing_term(double rho, double previous_rho,
                                          double previous_eta) const {
  const auto& ls = settings_.linear;
  if (ls.forcing == Forcing::Fixed) return ls.forcing_max;
  constexpr double gamma = 0.9;
  double eta = ls.forcing_max;
  if (previous_rho > 0) {
    const double ratio = rho / previous_rho;
    eta = gamma * ratio * ratio;
    const double safeguard = gamma * previous_eta * previous_eta;
    if (safeguard > 0.1) eta = std::max(eta, safeguard);
    eta = std::min(eta, ls.forcing_max);
  }
  if (rho > 0) eta = std::max(eta, 0.5 * settings_.newton.tolerance / rho);
  return std::max(ls.tolerance_floor, std::min(eta, ls.forcing_max));
}

double ElastoplasticProblem::merit() const {
  const double r = system_rhs_.l2_norm(), e = extra_residual_norm();
  return std::sqrt(r * r + e * e);
}

// Newton's method for one load increment. Convergence is measured by the residual scaled with
// the "force scale" Σ|B̄ᵀσ| per DoF (so that it is independent of units, mesh size and of the
// load level, and non-zero even when the nodal forces cancel, as in a homogeneous RVE), together
// with the scaled residual of any macro equations. The linear solves use the Eisenstat–Walker
// forcing term (forcing_term): loose while the residual is large, tightening as it converges,
// which keeps the convergence superlinear (quadratic with a direct solver) without solving the
// early iterations to round-off. A backtracking line search on |r| damps the
// overshoots of contact and plastic active-set changes far from the solution; near it the full
// step is always taken, so the quadratic rate is untouched.
bool ElastoplasticProblem::newton(double load) {
  set_load(load);
  NewtonRecord record;
  record.load_to = load;
  increment_cost_ = {};
  const auto& ns = settings_.newton;
  const auto scaled_residual = [&]() {
    const double r = system_rhs_.l2_norm(), s = force_scale_.l2_norm();
    return std::max(s > 0 ? r / s : (r > 0 ? 1.0 : 0.0), extra_residual());
  };
  assemble_system();
  double rho = scaled_residual(), phi = merit(), first = rho;
  Vector update(locally_owned_dofs_, mpi_communicator_),
      start(locally_owned_dofs_, mpi_communicator_);
  for (int iteration = 0;; ++iteration) {
    record.residuals.push_back(rho);
    if (std::getenv("CERMET_FE_DEBUG") && is_root())
      std::fprintf(stderr, "  newton %d: rho = %.3e, merit = %.3e, admissible %d\n", iteration, rho,
                   phi, int(iterate_admissible()));
    if (!std::isfinite(rho) || !std::isfinite(phi)) {
      record.failure = "the residual is not finite";
      break;
    }
    if (rho <= ns.tolerance && iterate_admissible()) {
      record.converged = true;
      break;
    }
    if (iteration >= ns.max_iterations) {
      std::ostringstream os;
      os << "no convergence in " << ns.max_iterations << " iterations (scaled residual " << rho
         << ", tolerance " << ns.tolerance << ")";
      record.failure = os.str();
      break;
    }
    if (iteration > 0 && rho > ns.divergence_factor * first) {
      record.failure = "the residual diverged";
      break;
    }
    const double eta = forcing_term(rho, iteration > 0 ? record.residuals[iteration - 1] : 0.0,
                                    record.forcing.empty() ? 0.0 : record.forcing.back());
    record.forcing.push_back(eta);
    try {
      update = 0;
      compute_newton_update(eta, update);
    } catch (const SolverControl::NoConvergence& e) {
      std::ostringstream os;
      os << "the linear solver did not converge (" << e.last_step << " iterations, residual "
         << e.last_residual << ")";
      record.failure = os.str();
      break;
    }
    ++timings_.newton_iterations;
    // Line search: u = u_k + α du with α = 1, 1/2, ... until |r| decreases (Armijo, 1e-4).
    start = solution_;
    double alpha = 1.0;
    for (int trial = 0;; ++trial) {
      Vector next(start);
      next.add(alpha, update);
      solution_ = next;
      apply_extra_update(alpha);
      assemble_system();
      const double phi_next = merit();
      if (phi_next <= (1.0 - 1e-4 * alpha) * phi || trial == kMaxLineSearchSteps) {
        phi = phi_next;
        break;
      }
      alpha *= 0.5;
    }
    rho = scaled_residual();
  }
  record.linear_iterations = increment_cost_.linear_iterations;
  record.cost = increment_cost_;
  timings_.linear_algebra.add(increment_cost_);
  newton_records_.push_back(record);
  return record.converged;
}

void ElastoplasticProblem::commit_history() {
  for (const auto& cell : triangulation_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (const auto& point : qp_data_.get_data(cell)) point->committed = point->current;
  }
}

void ElastoplasticProblem::follow_load_path(const std::vector<double>& targets,
                                            const std::function<void(double, int)>& on_converged) {
  double load = 0, previous_load = 0;
  bool have_previous = false;
  converged_solution_ = solution_;
  previous_solution_ = solution_;
  save_converged_state();
  std::size_t next = 0;
  double nominal = targets.front();
  // The first increment is where yielding starts under the load points: it is the hardest for
  // Newton (9 iterations at the full step on the main job's map, 3 + 8 in two halves), so it
  // starts smaller and the increments grow back (fe-newton.md §5).
  double increment = nominal * settings_.newton.first_increment;
  int halvings = 0;
  while (next < targets.size()) {
    const double target = targets[next];
    double trial = std::min(load + increment, target);
    if (target - trial <= 1e-12 * std::abs(target)) trial = target;

    // Predictor: linear extrapolation of the last two converged states.
    if (have_previous && load > previous_load) {
      const double factor = (trial - load) / (load - previous_load);
      Vector predicted(converged_solution_);
      predicted.add(factor, converged_solution_, -factor, previous_solution_);
      solution_ = predicted;
      extrapolate_extra_unknowns(factor);
    }
    ++timings_.load_increments;
    newton_records_.reserve(newton_records_.size() + 1);
    const bool ok = newton(trial);
    newton_records_.back().load_from = load;
    if (ok) {
      commit_history();
      previous_solution_ = converged_solution_;
      converged_solution_ = solution_;
      previous_load = load;
      have_previous = true;
      load = trial;
      save_converged_state();
      const bool reached = trial == target;
      on_converged(load, reached ? static_cast<int>(next) : -1);
      const auto& rec = newton_records_.back();
      std::ostringstream os;
      os << label_ << " step " << (next + 1) << "/" << targets.size() << "  load " << load << "  "
         << describe_state(load) << "  Newton " << rec.residuals.size() - 1 << " it ("
         << rec.linear_iterations << " linear, max " << rec.cost.max_linear_iterations
         << "/solve), residual " << rec.residuals.back() << std::setprecision(2) << std::fixed
         << "  assembly " << rec.cost.assembly_s << " s, setup " << rec.cost.preconditioner_s
         << " s (" << rec.cost.preconditioner_builds << "), solve " << rec.cost.solve_s << " s";
      progress(load / targets.back(), os.str());
      if (reached) {
        ++next;
        if (next < targets.size()) nominal = targets[next] - targets[next - 1];
      }
      // Grow after a converged increment (back from a cut-back or the smaller first one).
      if (halvings > 0) --halvings;
      increment = std::min(2 * increment, nominal);
    } else {
      // Cut back: restore the last converged state and retry with half the increment.
      solution_ = converged_solution_;
      restore_converged_state();
      ++timings_.cutbacks;
      ++halvings;
      const std::string why = newton_records_.back().failure;
      if (halvings > settings_.newton.max_cutbacks) {
        std::ostringstream os;
        os << label_ << ": Newton did not converge for the load increment " << load << " -> "
           << trial << " after " << settings_.newton.max_cutbacks
           << " cut-backs (fe.max_cutbacks); last attempt: " << why
           << ". Try more load steps (fe.load_steps), more iterations (fe.newton_max_iterations) "
              "or a looser fe.newton_tolerance";
        throw io::NumericalError(os.str());
      }
      increment *= 0.5;
      std::ostringstream os;
      os << label_ << ": cut-back " << halvings << " at load " << trial << " (" << why
         << "); retrying with increment " << increment;
      progress(load / targets.back(), os.str());
    }
  }
}

std::string ElastoplasticProblem::describe_state(double) const {
  std::ostringstream os;
  os << "plastic area " << 100.0 * plastic_area_fraction() << " %";
  return os.str();
}

void ElastoplasticProblem::progress(double fraction, const std::string& text) const {
  if (context_.quiet || !is_root()) return;
  if (!progress_line_) progress_line_ = std::make_unique<io::Progress>("cermet-fe", false, 0.0);
  progress_line_->update(std::clamp(fraction, 0.0, 1.0), text);
}

double ElastoplasticProblem::plastic_area_fraction() const {
  FEValues<dim> fe_values(mapping_, fe_, quadrature_, update_JxW_values);
  double plastic = 0, total = 0;
  for (const auto& cell : triangulation_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    const auto data = qp_data_.get_data(cell);
    for (unsigned q = 0; q < quadrature_.size(); ++q) {
      total += fe_values.JxW(q);
      if (data[q]->committed.eq_plastic_strain > 0) plastic += fe_values.JxW(q);
    }
  }
  plastic = Utilities::MPI::sum(plastic, mpi_communicator_);
  total = Utilities::MPI::sum(total, mpi_communicator_);
  return total > 0 ? plastic / total : 0.0;
}

double ElastoplasticProblem::max_eq_plastic_strain() const {
  double m = 0;
  for (const auto& cell : triangulation_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (const auto& point : qp_data_.get_data(cell))
      m = std::max(m, point->committed.eq_plastic_strain);
  }
  return Utilities::MPI::max(m, mpi_communicator_);
}

std::vector<std::shared_ptr<const QuadraturePointData>> ElastoplasticProblem::point_data(
    const CellIterator& cell) const {
  return qp_data_.get_data(cell);
}

namespace {
/// u = Ē·(x − x_ref): the macro part of an RVE displacement.
class MacroDisplacement : public Function<2> {
 public:
  MacroDisplacement(const Mandel4& strain, const Point<2>& origin)
      : Function<2>(2), e_(strain), origin_(origin) {}
  double value(const Point<2>& p, unsigned c) const override {
    const double dx = p[0] - origin_[0], dy = p[1] - origin_[1];
    const double exy = e_[3] / kSqrt2;
    return c == 0 ? e_[0] * dx + exy * dy : exy * dx + e_[1] * dy;
  }

 private:
  Mandel4 e_;
  Point<2> origin_;
};
}  // namespace

ElastoplasticProblem::Vector ElastoplasticProblem::total_displacement() const {
  Vector owned(locally_owned_dofs_, mpi_communicator_);
  const Mandel4 e = macro_strain();
  if (e[0] != 0 || e[1] != 0 || e[3] != 0)
    VectorTools::interpolate(mapping_, dof_handler_, MacroDisplacement(e, Point<2>(x0_m_, y0_m_)),
                             owned);
  Vector fluctuation(locally_owned_dofs_, mpi_communicator_);
  fluctuation = solution_;
  owned += fluctuation;
  Vector ghosted(locally_owned_dofs_, locally_relevant_dofs_, mpi_communicator_);
  ghosted = owned;
  return ghosted;
}

nlohmann::json ElastoplasticProblem::describe_discretisation() const {
  return {{"cells", triangulation_.n_global_active_cells()},
          {"cells_x", cells_x_},
          {"cells_y", cells_y_},
          {"cell_size_um", cell_size_m_ * 1e6},
          {"pixel_size_um", map_.pixel_size_m * 1e6},
          {"window_pixels", {window_.ix0, window_.iy0, window_.nx, window_.ny}},
          {"domain_um", {x0_m_ * 1e6, y0_m_ * 1e6, x1_m_ * 1e6, y1_m_ * 1e6}},
          {"degree", settings_.degree},
          {"dofs", dof_handler_.n_dofs()},
          {"quadrature_points", triangulation_.n_global_active_cells() * quadrature_.size()},
          {"dilatation", settings_.bbar ? "bbar" : "standard"},
          {"linear_solver", use_direct_ ? "direct (Amesos MUMPS)" : "CG + Trilinos AMG"},
          {"plane", scene::to_string(settings_.specimen.plane)},
          {"periodic", periodic_},
          {"mpi_ranks", Utilities::MPI::n_mpi_processes(mpi_communicator_)}};
}

nlohmann::json ElastoplasticProblem::describe_newton() const {
  nlohmann::json steps = nlohmann::json::array();
  int max_iterations = 0;
  double max_constant = 0;
  for (const auto& r : newton_records_) {
    const int its = static_cast<int>(r.residuals.size()) - 1;
    max_iterations = std::max(max_iterations, its);
    // Quadratic convergence: ρ_{k+1} ≈ C ρ_k² with C bounded in the asymptotic range (ρ_k ≤ 1e-3,
    // ρ_{k+1} above round-off). A linear rate r would give C = r/ρ_k, growing without bound.
    nlohmann::json constants = nlohmann::json::array();
    for (std::size_t k = 0; k + 1 < r.residuals.size(); ++k) {
      const double a = r.residuals[k], b = r.residuals[k + 1];
      if (a <= 1e-3 && a > 0 && b >= 1e-14) {
        constants.push_back(b / (a * a));
        if (r.converged) max_constant = std::max(max_constant, b / (a * a));
      }
    }
    steps.push_back({{"load_from", r.load_from},
                     {"load_to", r.load_to},
                     {"converged", r.converged},
                     {"iterations", its},
                     {"linear_iterations", r.linear_iterations},
                     {"cost", r.cost.to_json()},
                     {"residuals", r.residuals},
                     {"forcing", r.forcing},
                     {"quadratic_constants", constants},
                     {"failure", r.failure}});
  }
  int max_converged = 0;
  for (const auto& r : newton_records_)
    if (r.converged) max_converged = std::max(max_converged, int(r.residuals.size()) - 1);
  const auto& la = timings_.linear_algebra;
  return {{"increments", steps},
          {"max_iterations_per_increment", max_iterations},
          {"max_iterations_per_converged_increment", max_converged},
          {"max_linear_iterations_per_solve", la.max_linear_iterations},
          {"mean_linear_iterations_per_solve",
           la.linear_solves > 0 ? double(la.linear_iterations) / la.linear_solves : 0.0},
          {"forcing", settings_.linear.forcing == Forcing::Fixed ? "fixed" : "eisenstat_walker"},
          {"max_quadratic_constant", max_constant},
          {"tolerance", settings_.newton.tolerance}};
}

}  // namespace cermet::fe
