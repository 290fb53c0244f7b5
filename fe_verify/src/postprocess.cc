#include "postprocess.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/matrix_free/fe_point_evaluation.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <fstream>

#include "cermet/io/errors.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mixture/interface_gradient.hpp"
#include "cermet/scene/interface_metric.hpp"

namespace cermet::fe {

using namespace dealii;

namespace {

constexpr unsigned kFieldComponents = 5;  // σ_xx, σ_yy, σ_zz, σ_xy (tensor), ε̄_p

/// σ_int, its gradient and the stress components for ParaView, from the DG stress field. Units
/// in the names: MPa and MPa/um.
class StressPostprocessor : public DataPostprocessor<2> {
 public:
  void evaluate_vector_field(const DataPostprocessorInputs::Vector<2>& in,
                             std::vector<dealii::Vector<double>>& out) const override {
    for (unsigned p = 0; p < in.solution_values.size(); ++p) {
      FieldSample s;
      const auto& v = in.solution_values[p];
      s.stress = {v[0], v[1], v[2], kSqrt2 * v[3]};
      std::array<Mandel4, 2> grad;
      for (int d = 0; d < 2; ++d)
        grad[d] = {in.solution_gradients[p][0][d], in.solution_gradients[p][1][d],
                   in.solution_gradients[p][2][d], kSqrt2 * in.solution_gradients[p][3][d]};
      complete_intensity(s, grad);
      auto& o = out[p];
      for (int c = 0; c < 4; ++c) o[c] = v[c] * 1e-6;
      o[4] = s.sigma_int_Pa * 1e-6;
      o[5] = mean_stress(s.stress) * 1e-6;
      o[6] = s.grad_sigma_int_Pa_per_m[0] * 1e-12;
      o[7] = s.grad_sigma_int_Pa_per_m[1] * 1e-12;
      o[8] = std::hypot(o[6], o[7]);
      o[9] = v[4];
    }
  }
  std::vector<std::string> get_names() const override {
    return {"sigma_xx_MPa",
            "sigma_yy_MPa",
            "sigma_zz_MPa",
            "sigma_xy_MPa",
            "sigma_int_MPa",
            "sigma_mean_MPa",
            "grad_sigma_int_MPa_per_um",
            "grad_sigma_int_MPa_per_um",
            "grad_sigma_int_norm_MPa_per_um",
            "eq_plastic_strain"};
  }
  std::vector<DataComponentInterpretation::DataComponentInterpretation>
  get_data_component_interpretation() const override {
    using DCI = DataComponentInterpretation::DataComponentInterpretation;
    std::vector<DCI> i(10, DataComponentInterpretation::component_is_scalar);
    i[6] = i[7] = DataComponentInterpretation::component_is_part_of_vector;
    return i;
  }
  UpdateFlags get_needed_update_flags() const override { return update_values | update_gradients; }
};

/// Values and gradients of the 5-component stress field at the points of `cache`, averaged over
/// the cells that contain a point (as VectorTools::point_values does; its gradient variant does
/// not compile for n_components ≠ dim in deal.II 9.4).
using FieldValue = Tensor<1, kFieldComponents * 3>;  // 5 values, then ∂x and ∂y of each

std::vector<FieldValue> evaluate_field(const Utilities::MPI::RemotePointEvaluation<2>& cache,
                                       const DoFHandler<2>& dof_handler,
                                       const ElastoplasticProblem::Vector& vector) {
  std::vector<FieldValue> results, buffer;
  const auto evaluate = [&](const ArrayView<FieldValue>& values,
                            const Utilities::MPI::RemotePointEvaluation<2>::CellData& cell_data) {
    FEPointEvaluation<kFieldComponents, 2> evaluator(cache.get_mapping(), dof_handler.get_fe(),
                                                     update_values | update_gradients);
    std::vector<double> local(dof_handler.get_fe().n_dofs_per_cell());
    for (unsigned i = 0; i < cell_data.cells.size(); ++i) {
      typename DoFHandler<2>::active_cell_iterator cell(&cache.get_triangulation(),
                                                        cell_data.cells[i].first,
                                                        cell_data.cells[i].second, &dof_handler);
      const ArrayView<const Point<2>> unit_points(
          cell_data.reference_point_values.data() + cell_data.reference_point_ptrs[i],
          cell_data.reference_point_ptrs[i + 1] - cell_data.reference_point_ptrs[i]);
      cell->get_dof_values(vector, local.begin(), local.end());
      evaluator.reinit(cell, unit_points);
      evaluator.evaluate(local, EvaluationFlags::values | EvaluationFlags::gradients);
      for (unsigned q = 0; q < unit_points.size(); ++q) {
        FieldValue v;
        const auto value = evaluator.get_value(q);
        const auto gradient = evaluator.get_gradient(q);
        for (unsigned c = 0; c < kFieldComponents; ++c) {
          v[c] = value[c];
          v[kFieldComponents + 2 * c] = gradient[c][0];
          v[kFieldComponents + 2 * c + 1] = gradient[c][1];
        }
        values[q + cell_data.reference_point_ptrs[i]] = v;
      }
    }
  };
  cache.evaluate_and_process<FieldValue>(results, buffer, evaluate);
  if (cache.is_map_unique()) return results;
  const auto& ptr = cache.get_point_ptrs();
  std::vector<FieldValue> unique(ptr.size() - 1);
  for (unsigned i = 0; i + 1 < ptr.size(); ++i) {
    if (ptr[i + 1] == ptr[i]) continue;
    for (unsigned k = ptr[i]; k < ptr[i + 1]; ++k) unique[i] += results[k];
    unique[i] /= double(ptr[i + 1] - ptr[i]);
  }
  return unique;
}

}  // namespace

StressField::StressField(const ElastoplasticProblem& problem)
    : problem_(problem),
      fe_(FE_DGQArbitraryNodes<2>(QGauss<1>(problem.settings().degree + 1)), kFieldComponents),
      dof_handler_(problem.triangulation()) {
  dof_handler_.distribute_dofs(fe_);
  IndexSet relevant;
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant);
  field_.reinit(dof_handler_.locally_owned_dofs(), relevant, problem.mpi_communicator());
  // The base element's nodes are the Gauss points: match them to the quadrature points.
  const auto& nodes = fe_.base_element(0).get_unit_support_points();
  const auto& qpoints = problem.quadrature().get_points();
  dof_to_point_.resize(nodes.size());
  for (unsigned i = 0; i < nodes.size(); ++i) {
    unsigned best = 0;
    for (unsigned q = 1; q < qpoints.size(); ++q)
      if (nodes[i].distance(qpoints[q]) < nodes[i].distance(qpoints[best])) best = q;
    AssertThrow(nodes[i].distance(qpoints[best]) < 1e-12, ExcInternalError());
    dof_to_point_[i] = best;
  }
}

StressField::~StressField() { dof_handler_.clear(); }

void StressField::update() {
  ElastoplasticProblem::Vector owned(dof_handler_.locally_owned_dofs(),
                                     problem_.mpi_communicator());
  dealii::Vector<double> local(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const auto data = problem_.point_data(cell);
    for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i) {
      const auto [component, node] = fe_.system_to_component_index(i);
      const QuadraturePointData& p = *data[dof_to_point_[node]];
      local(i) = component < 3    ? p.stress[component]
                 : component == 3 ? p.stress[3] / kSqrt2
                                  : p.current.eq_plastic_strain;
    }
    cell->set_dof_values(local, owned);
  }
  owned.compress(VectorOperation::insert);
  field_ = owned;
}

std::vector<FieldSample> StressField::sample(const std::vector<Point2>& points) const {
  std::vector<Point<2>> p;
  p.reserve(points.size());
  for (const auto& x : points) p.emplace_back(x[0], x[1]);
  Utilities::MPI::RemotePointEvaluation<2> cache;
  cache.reinit(p, problem_.triangulation(), problem_.mapping());
  const auto values = evaluate_field(cache, dof_handler_, field_);
  const auto u = problem_.total_displacement();
  const auto displacement = VectorTools::point_values<2>(cache, problem_.dof_handler(), u);
  std::vector<FieldSample> out(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    FieldSample& s = out[k];
    s.x_m = points[k];
    s.found = cache.point_found(k);
    if (!s.found) continue;
    const auto& v = values[k];
    s.stress = {v[0], v[1], v[2], kSqrt2 * v[3]};
    s.eq_plastic_strain = v[4];
    std::array<Mandel4, 2> grad;
    const auto g = [&](unsigned c, int d) { return v[kFieldComponents + 2 * c + d]; };
    for (int d = 0; d < 2; ++d) grad[d] = {g(0, d), g(1, d), g(2, d), kSqrt2 * g(3, d)};
    complete_intensity(s, grad);
    s.displacement_m = {displacement[k][0], displacement[k][1]};
  }
  return out;
}

void StressField::write(const std::filesystem::path& dir, const std::string& base, unsigned step,
                        double time) {
  const MPI_Comm comm = problem_.mpi_communicator();
  DataOut<2> data_out;
  data_out.attach_triangulation(problem_.triangulation());
  const auto u = problem_.total_displacement();
  data_out.add_data_vector(problem_.dof_handler(), u, std::vector<std::string>(2, "displacement_m"),
                           std::vector<DataComponentInterpretation::DataComponentInterpretation>(
                               2, DataComponentInterpretation::component_is_part_of_vector));
  StressPostprocessor postprocessor;
  data_out.add_data_vector(dof_handler_, field_, postprocessor);

  // Cell data: the material of the cell's first quadrature point and the MPI rank.
  const auto& tria = problem_.triangulation();
  dealii::Vector<float> phase(tria.n_active_cells()), c(tria.n_active_cells()),
      rank(tria.n_active_cells());
  for (const auto& cell : tria.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const auto data = problem_.point_data(cell);
    phase(cell->active_cell_index()) = static_cast<float>(data[0]->phase);
    c(cell->active_cell_index()) = data[0]->tic_fraction;
    rank(cell->active_cell_index()) = static_cast<float>(tria.locally_owned_subdomain());
  }
  data_out.add_data_vector(phase, "phase", DataOut<2>::type_cell_data);
  data_out.add_data_vector(c, "tic_fraction", DataOut<2>::type_cell_data);
  data_out.add_data_vector(rank, "mpi_rank", DataOut<2>::type_cell_data);
  data_out.build_patches(problem_.mapping(), problem_.settings().degree);

  // deal.II checks its own writes (ExcIO and friends); a failure there is a file that cannot be
  // written (a full disk, no permission), reported as such in one line.
  const auto write_files = [&] {
    const std::string pvtu =
        data_out.write_vtu_with_pvtu_record(dir.string() + "/", base, step, comm, 4, 0);
    pvd_records_.emplace_back(time, pvtu);

    // HDF5 + XDMF; duplicate vertices are kept so that jumps at interfaces survive.
    DataOutBase::DataOutFilter filter(DataOutBase::DataOutFilterFlags(false, true));
    data_out.write_filtered_data(filter);
    const std::string h5 = base + "_" + Utilities::int_to_string(step, 4) + ".h5";
    data_out.write_hdf5_parallel(filter, (dir / h5).string(), comm);
    xdmf_entries_.push_back(data_out.create_xdmf_entry(filter, h5, time, comm));
    files_.push_back(pvtu);
    files_.push_back(h5);

    // The records list every step so far; write_xdmf_file needs the patches of a DataOut.
    data_out.write_xdmf_file(xdmf_entries_, (dir / (base + ".xdmf")).string(), comm);
    if (problem_.is_root()) {
      std::ofstream pvd(dir / (base + ".pvd"));
      DataOutBase::write_pvd_record(pvd, pvd_records_);
      io::check_written(pvd, dir / (base + ".pvd"));
    }
  };
  try {
    write_files();
  } catch (const dealii::ExceptionBase&) {
    throw io::OutputError(io::output_message(dir / base, "the field files (VTU, HDF5, XDMF)"));
  }
}

std::vector<std::string> StressField::finish(const std::filesystem::path& dir,
                                             const std::string& base) {
  (void)dir;
  if (pvd_records_.empty()) return {};
  auto files = files_;
  files.push_back(base + ".pvd");
  files.push_back(base + ".xdmf");
  return files;
}

// ----------------------------------------------------------------------------- postprocess ----

nlohmann::json postprocess(const ElastoplasticProblem& problem, const StressField& field,
                           const std::filesystem::path& dir, const std::string& prefix) {
  const Settings& s = problem.settings();
  const bool root = problem.is_root();
  const bool files = !dir.empty();
  nlohmann::json out;
  const auto on_root = [&](const std::vector<Point2>& p) {
    return root ? p : std::vector<Point2>{};
  };

  if (!s.probe_points_m.empty()) {
    const auto samples = field.sample(on_root(s.probe_points_m));
    nlohmann::json probes = nlohmann::json::array();
    for (const auto& x : samples) probes.push_back(to_json(x));
    out["probes"] = probes;
  }

  if (s.sample_points) {
    // Every rank reads the file, so that a bad file fails everywhere alike.
    const auto points = read_points_csv(*s.sample_points);
    const auto samples = field.sample(on_root(points));
    if (root) {
      std::vector<double> sig;
      std::size_t found = 0;
      for (const auto& x : samples)
        if (x.found) ++found, sig.push_back(x.sigma_int_Pa * 1e-6);
      if (files) write_samples_csv(dir / (prefix + "samples.csv"), samples);
      out["sample_points"] = {{"file", s.sample_points->string()},
                              {"output", prefix + "samples.csv"},
                              {"points", samples.size()},
                              {"found", found},
                              {"sigma_int_MPa", statistics(sig)}};
    }
  }

  // The regular grid: one sample per pixel centre unless a spacing is given.
  const double spacing = s.grid_spacing_m > 0 ? s.grid_spacing_m : problem.map().pixel_size_m;
  const RegularGrid grid = regular_grid(problem.domain_m(), spacing);
  {
    const auto samples = field.sample(on_root(grid.points()));
    if (root) {
      if (files) {
        write_samples_csv(dir / (prefix + "grid.csv"), samples);
        write_grid_hdf5(dir / (prefix + "grid.h5"), grid, samples);
      }
      std::vector<double> sig, grad;
      for (const auto& x : samples)
        if (x.found) {
          sig.push_back(x.sigma_int_Pa * 1e-6);
          grad.push_back(std::hypot(x.grad_sigma_int_Pa_per_m[0], x.grad_sigma_int_Pa_per_m[1]) *
                         1e-12);
        }
      out["grid"] = {{"output", {prefix + "grid.csv", prefix + "grid.h5"}},
                     {"nx", grid.nx},
                     {"ny", grid.ny},
                     {"spacing_um", spacing * 1e6},
                     {"origin_um", {grid.x0_m * 1e6, grid.y0_m * 1e6}},
                     {"sigma_int_MPa", statistics(sig)},
                     {"grad_sigma_int_MPa_per_um", statistics(grad)}};

      // The interface-gradient operator on this grid (docs/theory/interface-gradient.md §3): the
      // field resolves the larger of the sampling spacing and the cell size (the stress field is
      // one polynomial per cell), and that is the derivative length.
      const double resolution = std::max(spacing, problem.cell_size_m());
      const auto gradient = mixture::interface_gradient(
          problem.map(), stress_intensity_field(grid, samples, resolution),
          scene::gradient_settings(s.interface_metric, resolution), s.metric_region);
      const std::string csv = gradient.paths.empty() ? "" : prefix + "interface_gradients.csv";
      if (files && !csv.empty()) mixture::write_gradient_paths_csv(dir / csv, gradient);
      out["interface_gradient"] = mixture::to_json(gradient);
      out["interface_gradient"]["output"] = csv;
    }
  }

  // Every rank returns the same record.
  return nlohmann::json::parse(
      Utilities::MPI::broadcast(problem.mpi_communicator(), out.dump(), 0));
}

}  // namespace cermet::fe
