#include "postprocess.h"

#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_dgq.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_tools.h>
#include <deal.II/matrix_free/fe_point_evaluation.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <cmath>
#include <fstream>
#include <map>
#include <unordered_map>
#include <unordered_set>

#include "cermet/io/errors.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/mixture/interface_gradient.hpp"
#include "cermet/mixture/stress_measures.hpp"
#include "cermet/scene/interface_metric.hpp"

namespace cermet::fe {

using namespace dealii;

namespace {

constexpr unsigned kFieldComponents = 5;  // σ_xx, σ_yy, σ_zz, σ_xy (tensor), ε̄_p

/// σ_int, its gradient and the stress components for ParaView, from the nodal stress field. SI
/// units, stated in the names (Pa, Pa/m), as in the MCA's snapshots (fe-output.md §1).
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
      for (int c = 0; c < 4; ++c) o[c] = v[c];
      o[4] = s.sigma_int_Pa;
      o[5] = mean_stress(s.stress);
      o[6] = s.grad_sigma_int_Pa_per_m[0];
      o[7] = s.grad_sigma_int_Pa_per_m[1];
      o[8] = std::hypot(o[6], o[7]);
      o[9] = v[4];
    }
  }
  std::vector<std::string> get_names() const override {
    return {"stress_xx_Pa",
            "stress_yy_Pa",
            "stress_zz_Pa",
            "stress_xy_Pa",
            "stress_intensity_Pa",
            "mean_stress_Pa",
            "grad_stress_intensity_Pa_per_m",
            "grad_stress_intensity_Pa_per_m",
            "grad_stress_intensity_norm_Pa_per_m",
            "plastic_strain"};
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

/// The unit support points of a scalar element as (ξ, η) pairs.
std::vector<std::array<double, 2>> unit_points(const FiniteElement<2>& fe) {
  std::vector<std::array<double, 2>> p;
  for (const auto& x : fe.get_unit_support_points()) p.push_back({x[0], x[1]});
  return p;
}

}  // namespace

StressField::StressField(const ElastoplasticProblem& problem)
    : problem_(problem),
      fe_(FE_DGQArbitraryNodes<2>(QGauss<1>(problem.settings().degree + 1)), kFieldComponents),
      dof_handler_(problem.triangulation()),
      limiter_(problem.settings().degree, unit_points(fe_.base_element(0))),
      nodal_fe_(FE_Q<2>(problem.settings().degree), kFieldComponents),
      nodal_dof_handler_(problem.triangulation()) {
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
  nodal_dof_handler_.distribute_dofs(nodal_fe_);
  IndexSet nodal_relevant;
  DoFTools::extract_locally_relevant_dofs(nodal_dof_handler_, nodal_relevant);
  nodal_field_.reinit(nodal_dof_handler_.locally_owned_dofs(), nodal_relevant,
                      problem.mpi_communicator());
}

StressField::~StressField() {
  nodal_dof_handler_.clear();
  dof_handler_.clear();
}

void StressField::limit_plastic_strain(dealii::Vector<double>& local) const {
  // ε̄_p ≥ 0 at every Gauss point, but the polynomial through them undershoots where a plastic
  // front crosses the cell: limit it (fe-output.md §2).
  std::vector<double> nodal(fe_.base_element(0).n_dofs_per_cell());
  std::vector<unsigned> index(nodal.size());
  for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i) {
    const auto [component, node] = fe_.system_to_component_index(i);
    if (component == kFieldComponents - 1) nodal[node] = local(i), index[node] = i;
  }
  if (limiter_.limit(nodal) == 1.0) return;
  for (unsigned node = 0; node < nodal.size(); ++node) local(index[node]) = nodal[node];
}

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
    limit_plastic_strain(local);
    cell->set_dof_values(local, owned);
  }
  owned.compress(VectorOperation::insert);
  field_ = owned;
  update_nodal_field();
}

void StressField::update_nodal_field() {
  // Each node gets the mean of the DG values of the cells that share it: a convex combination, so
  // the nodal ε̄_p is ≥ 0 as the limited DG field is (fe-output.md §3).
  const auto& dg = fe_.base_element(0);
  const auto& nodes = nodal_fe_.base_element(0).get_unit_support_points();
  FullMatrix<double> dg_at_node(nodes.size(), dg.n_dofs_per_cell());
  for (unsigned s = 0; s < nodes.size(); ++s)
    for (unsigned i = 0; i < dg.n_dofs_per_cell(); ++i)
      dg_at_node(s, i) = dg.shape_value(i, nodes[s]);
  NodalVector sum(nodal_field_), count(nodal_field_);
  sum = 0, count = 0;
  dealii::Vector<double> local(fe_.n_dofs_per_cell());
  std::vector<types::global_dof_index> nodal_dofs(nodal_fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    cell->get_dof_values(field_, local);
    const typename DoFHandler<2>::active_cell_iterator nodal_cell(
        &problem_.triangulation(), cell->level(), cell->index(), &nodal_dof_handler_);
    nodal_cell->get_dof_indices(nodal_dofs);
    for (unsigned j = 0; j < nodal_fe_.n_dofs_per_cell(); ++j) {
      const auto [component, node] = nodal_fe_.system_to_component_index(j);
      double v = 0;
      for (unsigned i = 0; i < fe_.n_dofs_per_cell(); ++i) {
        const auto [c, dg_node] = fe_.system_to_component_index(i);
        if (c == component) v += dg_at_node(node, dg_node) * local(i);
      }
      sum(nodal_dofs[j]) += v;
      count(nodal_dofs[j]) += 1;
    }
  }
  sum.compress(VectorOperation::add);
  count.compress(VectorOperation::add);
  for (const auto i : nodal_field_.locally_owned_elements()) nodal_field_(i) = sum(i) / count(i);
  // A limited polynomial evaluated at a node is ≥ 0 up to round-off (−1e-18 seen): clear that.
  std::vector<types::global_dof_index> dofs(nodal_fe_.n_dofs_per_cell());
  for (const auto& cell : nodal_dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    cell->get_dof_indices(dofs);
    for (unsigned j = 0; j < dofs.size(); ++j)
      if (nodal_fe_.system_to_component_index(j).first == kFieldComponents - 1 &&
          nodal_field_.in_local_range(dofs[j]))
        nodal_field_(dofs[j]) = std::max(0.0, nodal_field_(dofs[j]));
  }
  nodal_field_.update_ghost_values();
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
  data_out.add_data_vector(nodal_dof_handler_, nodal_field_, postprocessor);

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
  // The step's label (bending angle in degrees) as the VTU's TIME field data too.
  DataOutBase::VtkFlags vtk_flags(time, step);
  data_out.set_flags(vtk_flags);

  // deal.II checks its own writes (ExcIO and friends); a failure there is a file that cannot be
  // written (a full disk, no permission), reported as such in one line.
  const auto write_files = [&] {
    const std::string pvtu =
        data_out.write_vtu_with_pvtu_record(dir.string() + "/", base, step, comm, 4, 0);
    pvd_records_.emplace_back(time, pvtu);

    // HDF5 + XDMF on shared nodes (fe-output.md §3), gathered over the ranks.
    const std::string h5 = base + "_" + Utilities::int_to_string(step, 4) + ".h5";
    const auto [nodes, cells] = write_nodal_hdf5(dir / h5);
    nodal_steps_.push_back({h5, time, nodes, cells});
    files_.push_back(pvtu);
    files_.push_back(h5);
    if (problem_.is_root()) write_nodal_xdmf(dir / (base + ".xdmf"));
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

namespace {

/// One node of the nodal output as a rank sends it: global id (the node's component-0 DoF of the
/// nodal field), position, displacement and the five nodal field values.
struct NodeRecord {
  types::global_dof_index id;
  double x, y, ux, uy;
  double value[kFieldComponents];
  template <class Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    archive& id& x& y& ux& uy& value;
  }
};
/// One linear sub-cell: its corner nodes (global ids) and the cell's data.
struct CellRecord {
  types::global_dof_index node[4];
  float phase, tic_fraction, rank;
  template <class Archive>
  void serialize(Archive& archive, unsigned /*version*/) {
    archive& node& phase& tic_fraction& rank;
  }
};

}  // namespace

std::pair<std::uint64_t, std::uint64_t> StressField::write_nodal_hdf5(
    const std::filesystem::path& file) const {
  const unsigned k = problem_.settings().degree;
  const auto& q = nodal_fe_.base_element(0);
  const auto& unit_nodes = q.get_unit_support_points();
  const auto& u_fe = problem_.dof_handler().get_fe();
  AssertThrow(u_fe.n_dofs_per_cell() == 2 * unit_nodes.size(), ExcInternalError());
  // Lexicographic node (i, j) → the element's own (hierarchic) node number.
  const std::vector<unsigned> lex = FETools::lexicographic_to_hierarchic_numbering<2>(k);
  const auto u = problem_.total_displacement();

  std::vector<NodeRecord> nodes;
  std::vector<CellRecord> cells;
  std::unordered_set<types::global_dof_index> seen;
  std::vector<types::global_dof_index> dofs(nodal_fe_.n_dofs_per_cell());
  std::vector<types::global_dof_index> u_dofs(u_fe.n_dofs_per_cell());
  std::vector<types::global_dof_index> id(unit_nodes.size());
  const auto& tria = problem_.triangulation();
  for (const auto& cell : nodal_dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    cell->get_dof_indices(dofs);
    const typename DoFHandler<2>::active_cell_iterator u_cell(&tria, cell->level(), cell->index(),
                                                              &problem_.dof_handler());
    u_cell->get_dof_indices(u_dofs);
    for (unsigned s = 0; s < unit_nodes.size(); ++s) {
      id[s] = dofs[nodal_fe_.component_to_system_index(0, s)];
      if (!seen.insert(id[s]).second) continue;
      const Point<2> x = problem_.mapping().transform_unit_to_real_cell(cell, unit_nodes[s]);
      NodeRecord r{id[s],
                   x[0],
                   x[1],
                   u[u_dofs[u_fe.component_to_system_index(0, s)]],
                   u[u_dofs[u_fe.component_to_system_index(1, s)]],
                   {}};
      for (unsigned c = 0; c < kFieldComponents; ++c)
        r.value[c] = nodal_field_(dofs[nodal_fe_.component_to_system_index(c, s)]);
      nodes.push_back(r);
    }
    const auto data = problem_.point_data(cell);
    for (unsigned j = 0; j < k; ++j)
      for (unsigned i = 0; i < k; ++i) {
        const auto at = [&](unsigned a, unsigned b) { return id[lex[a + (k + 1) * b]]; };
        cells.push_back({{at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)},
                         static_cast<float>(data[0]->phase),
                         static_cast<float>(data[0]->tic_fraction),
                         static_cast<float>(tria.locally_owned_subdomain())});
      }
  }
  const MPI_Comm comm = problem_.mpi_communicator();
  const auto all_nodes = Utilities::MPI::gather(comm, nodes, 0);
  const auto all_cells = Utilities::MPI::gather(comm, cells, 0);
  if (!problem_.is_root()) return {0, 0};

  // Dense node numbers in the order of the global ids; a node two ranks share is written once.
  std::map<types::global_dof_index, const NodeRecord*> by_id;
  for (const auto& part : all_nodes)
    for (const auto& r : part) by_id.emplace(r.id, &r);
  std::unordered_map<types::global_dof_index, std::uint64_t> dense;
  const std::size_t n = by_id.size();
  std::vector<double> xyz(3 * n), displacement(3 * n), stress(9 * n), intensity(n), mean(n),
      plastic(n);
  std::size_t m = 0;
  for (const auto& [global, r] : by_id) {
    dense.emplace(global, m);
    xyz[3 * m] = r->x, xyz[3 * m + 1] = r->y, xyz[3 * m + 2] = 0;
    displacement[3 * m] = r->ux, displacement[3 * m + 1] = r->uy, displacement[3 * m + 2] = 0;
    const mixture::PlaneStress3 sigma{r->value[0], r->value[1], r->value[3], r->value[2]};
    const double t[9] = {sigma.xx, sigma.xy, 0, sigma.xy, sigma.yy, 0, 0, 0, sigma.zz};
    std::copy(t, t + 9, stress.begin() + 9 * m);
    intensity[m] = mixture::stress_intensity(sigma);
    mean[m] = mixture::mean_stress(sigma);
    plastic[m] = r->value[4];
    ++m;
  }
  std::vector<std::uint64_t> connectivity;
  std::vector<float> phase, tic, rank;
  for (const auto& part : all_cells)
    for (const auto& c : part) {
      for (const auto node : c.node) connectivity.push_back(dense.at(node));
      phase.push_back(c.phase), tic.push_back(c.tic_fraction), rank.push_back(c.rank);
    }
  const std::uint64_t n_cells = phase.size();
  io::h5::Writer f(file);
  f.write("nodes", xyz, {n, 3});
  f.write("cells", connectivity, {n_cells, 4});
  // The MCA snapshots' names and units (file-contract.md §4), so that one colour map fits both.
  f.write("displacement_m", displacement, {n, 3});
  f.write("stress_Pa", stress, {n, 9});
  f.write("stress_intensity_Pa", intensity, {n});
  f.write("mean_stress_Pa", mean, {n});
  f.write("plastic_strain", plastic, {n});
  f.write("phase", phase, {n_cells});
  f.write("tic_fraction", tic, {n_cells});
  f.write("mpi_rank", rank, {n_cells});
  f.attribute("/", "source", std::string("cermet-fe"));
  f.close();
  return {n, n_cells};
}

void StressField::write_nodal_xdmf(const std::filesystem::path& xdmf) const {
  std::ofstream out(xdmf);
  out << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"2.0\">\n <Domain>\n"
      << "  <Information Name=\"time_axis\" Value=\"" << time_axis_ << "\"/>\n"
      << "  <Grid Name=\"fe\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  char time[32];
  for (const auto& e : nodal_steps_) {
    const auto item = [&](const char* name, std::uint64_t rows, int columns, const char* type,
                          int precision) {
      out << "      <DataItem Dimensions=\"" << rows;
      if (columns > 1) out << " " << columns;
      out << "\" NumberType=\"" << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">"
          << e.h5 << ":/" << name << "</DataItem>\n";
    };
    const auto attribute = [&](const char* name, const char* kind, const char* center, int columns,
                               const char* type, int precision) {
      out << "    <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\""
          << center << "\">\n";
      item(name, std::string(center) == "Cell" ? e.cells : e.nodes, columns, type, precision);
      out << "    </Attribute>\n";
    };
    std::snprintf(time, sizeof time, "%.9g", e.time);
    out << "   <Grid Name=\"" << e.h5 << "\" GridType=\"Uniform\">\n"
        << "    <Time Value=\"" << time << "\"/>\n"
        << "    <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << e.cells << "\">\n";
    item("cells", e.cells, 4, "UInt", 8);
    out << "    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n";
    item("nodes", e.nodes, 3, "Float", 8);
    out << "    </Geometry>\n";
    attribute("displacement_m", "Vector", "Node", 3, "Float", 8);
    attribute("stress_Pa", "Tensor", "Node", 9, "Float", 8);
    attribute("stress_intensity_Pa", "Scalar", "Node", 1, "Float", 8);
    attribute("mean_stress_Pa", "Scalar", "Node", 1, "Float", 8);
    attribute("plastic_strain", "Scalar", "Node", 1, "Float", 8);
    attribute("phase", "Scalar", "Cell", 1, "Float", 4);
    attribute("tic_fraction", "Scalar", "Cell", 1, "Float", 4);
    attribute("mpi_rank", "Scalar", "Cell", 1, "Float", 4);
    out << "   </Grid>\n";
  }
  out << "  </Grid>\n </Domain>\n</Xdmf>\n";
  io::check_written(out, xdmf);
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
                           const std::filesystem::path& dir, const std::string& prefix,
                           const TimeLabel& time) {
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
        write_grid_hdf5(dir / (prefix + "grid.h5"), grid, samples, time);
      }
      std::vector<double> sig, grad;
      for (const auto& x : samples)
        if (x.found) {
          sig.push_back(x.sigma_int_Pa * 1e-6);
          grad.push_back(std::hypot(x.grad_sigma_int_Pa_per_m[0], x.grad_sigma_int_Pa_per_m[1]) *
                         1e-12);
        }
      out["grid"] = {{"output", {prefix + "grid.csv", prefix + "grid.h5", prefix + "grid.xdmf"}},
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
