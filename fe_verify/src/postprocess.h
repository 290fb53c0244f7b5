#pragma once
// Post-processing shared by both problems: the quadrature-point stresses as a discontinuous
// field (FE_DGQArbitraryNodes on the Gauss points: it interpolates the stored stresses exactly
// and keeps the jumps at material interfaces), σ_int and its gradient from it, sampling at
// arbitrary points (Utilities::MPI::RemotePointEvaluation, MPI-aware), the interface-gradient
// operator on the grid samples (cermet/mixture/interface_gradient.hpp), and the VTU + PVD and
// HDF5 + XDMF output for ParaView (SI units; docs/theory/fe-output.md).
//
// Two representations, each for its use:
// - the DG field (sampling, the comparison): the stored quadrature-point values, jumps kept; its
//   ε̄_p is limited cell by cell so that it is nowhere negative (a Bernstein-coefficient
//   positivity limiter that keeps the cell mean, fe-output.md §2);
// - the nodal field (ParaView): the DG values averaged at the nodes of a continuous FE_Q space,
//   so that the HDF5 + XDMF output carries point data on shared nodes (fe-output.md §3).
#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cermet/fe/positivity_limiter.hpp"
#include "elastoplastic.h"
#include "sampling.h"

namespace cermet::fe {

class StressField {
 public:
  explicit StressField(const ElastoplasticProblem& problem);
  ~StressField();

  /// Copies the current quadrature-point stresses and plastic strains into the field.
  void update();
  /// Fields at the points; collective: every rank calls it, points given on rank 0 only (the
  /// others pass an empty list); the samples are returned on rank 0.
  std::vector<FieldSample> sample(const std::vector<Point2>& points) const;
  /// Writes <base>_<step>.vtu/.pvtu and <base>_<step>.h5 into `dir` and records them for the
  /// PVD and XDMF files (rewritten after every step). `time` labels the step: the bending angle in
  /// degrees, as the MCA's snapshots do, or the RVE's macroscopic strain.
  void write(const std::filesystem::path& dir, const std::string& base, unsigned step, double time);
  /// The name of the quantity `time` is (XDMF time axis): bending_angle_deg, macro_strain_xx.
  void set_time_axis(std::string axis) { time_axis_ = std::move(axis); }
  /// The names of all files written (VTU/PVTU, HDF5, PVD, XDMF).
  std::vector<std::string> finish(const std::filesystem::path& dir, const std::string& base);

 private:
  const ElastoplasticProblem& problem_;
  using NodalVector = dealii::LinearAlgebra::distributed::Vector<double>;
  /// Limits the ε̄_p values `local` (one cell's DoF values of fe_) so that the cell's polynomial
  /// is nowhere negative, keeping its mean.
  void limit_plastic_strain(dealii::Vector<double>& local) const;
  /// The nodal averages of the DG field (nodal_field_), ghosted.
  void update_nodal_field();
  /// The nodal field and the displacement on shared nodes, gathered on rank 0 and written as
  /// `file` (fe-output.md §3); returns the number of nodes and of (linear) cells written.
  std::pair<std::uint64_t, std::uint64_t> write_nodal_hdf5(const std::filesystem::path& file) const;
  /// The XDMF index of every nodal HDF5 file written so far (rank 0).
  void write_nodal_xdmf(const std::filesystem::path& xdmf) const;
  struct NodalStep {
    std::string h5;
    double time;
    std::uint64_t nodes, cells;
  };
  std::vector<NodalStep> nodal_steps_;
  std::string time_axis_ = "bending_angle_deg";

  dealii::FESystem<2> fe_;
  dealii::DoFHandler<2> dof_handler_;
  ElastoplasticProblem::Vector field_;  ///< ghosted: σ_xx, σ_yy, σ_zz, σ_xy, ε̄_p
  std::vector<unsigned> dof_to_point_;  ///< base-element DoF → quadrature point
  PositivityLimiter limiter_;           ///< ε̄_p ≥ 0 in every cell (fe-output.md §2)
  dealii::FESystem<2> nodal_fe_;        ///< continuous FE_Q of the same degree, 5 components
  dealii::DoFHandler<2> nodal_dof_handler_;
  NodalVector nodal_field_;  ///< ghosted, same components as field_
  std::vector<std::pair<double, std::string>> pvd_records_;
  std::vector<std::string> files_;
};

/// Everything after a solve: probes, samples at the given points, the regular grid, the
/// interface-gradient operator on it (files written into `dir` when not empty). Collective; the
/// result is the same JSON on every rank.
nlohmann::json postprocess(const ElastoplasticProblem& problem, const StressField& field,
                           const std::filesystem::path& dir, const std::string& prefix,
                           const TimeLabel& time);

}  // namespace cermet::fe
