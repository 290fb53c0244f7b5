// The continuum with the MCA's own stepped hole (docs/theory/boundary-stress.md §5.2): deal.II
// solves plane-stress elasticity on the plate of the boundary-stress harness
// (tests/mca/hole_problem.hpp) with the hole the lattice has — the union of the hexagons of the
// missing automata — instead of the smooth circle, the exact Kirsch/Lamé displacement prescribed
// on the faces shared with the prescribed automata (r >= b = 3a). Its stress at the automata's
// centres tells which part of the first row's error against the smooth hole is the staircase's
// (the continuum shows it too) and which the lattice's own.
//
// The mesh is exact: every free automaton's hexagon (face-to-face width d) is cut into three
// rhombi meeting at its centre, so the stepped hole and the outer ring are those of the lattice
// to round-off, and each centre is a mesh vertex. The only discretisation is the FE's (FE_Q(2),
// local refinement towards the hole), checked by one more refinement.
#include <gtest/gtest.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparse_direct.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "cermet/mca/boundary_stress.hpp"
#include "hole_problem.hpp"

namespace {

using cermet::mca::BoundaryStress;
using cermet::mca::test_support::HoleProblem;
using cermet::mca::test_support::KirschField;
using cermet::mca::test_support::to_polar;

constexpr unsigned kHoleBoundary = 1;   ///< traction-free faces (shared with missing automata)
constexpr unsigned kOuterBoundary = 0;  ///< faces shared with prescribed automata (r >= b)

/// Cartesian in-plane stress (Pa).
struct Stress {
  double xx = 0, yy = 0, xy = 0;
};

/// The exact infinite-plate displacement as a deal.II boundary function (coordinates from the
/// hole's centre).
class ExactDisplacement : public dealii::Function<2> {
 public:
  explicit ExactDisplacement(const KirschField& f) : dealii::Function<2>(2), field_(f) {}
  double value(const dealii::Point<2>& p, const unsigned int component) const override {
    return field_.displacement(p[0], p[1])[component];
  }

 private:
  KirschField field_;
};

/// The free automata (r < b) of a relaxed harness plate as a mesh: three rhombi per hexagon,
/// material id = the automaton's index in the model; faces shared with a missing automaton get
/// kHoleBoundary, those shared with a prescribed one kOuterBoundary.
void hexagon_mesh(const HoleProblem::Relaxed& x, dealii::Triangulation<2>& tria,
                  double free_radius_m = 0) {
  if (free_radius_m == 0) free_radius_m = x.b_m;
  const double d = x.d_m, rv = d / std::sqrt(3.0);  // hexagon circumradius
  std::vector<dealii::Point<2>> vertices;
  std::vector<dealii::CellData<2>> cells;
  std::map<std::pair<long long, long long>, unsigned> index;  // merged by position (1e-4·d grid:
  // distinct vertices are >= d/√3 apart, round-off is ~1e-12·d)
  const auto vertex = [&](double px, double py) {
    const auto key = std::make_pair(std::llround(px / d * 1e4), std::llround(py / d * 1e4));
    const auto [it, inserted] = index.emplace(key, unsigned(vertices.size()));
    if (inserted) vertices.emplace_back(px, py);
    return it->second;
  };
  for (std::size_t i = 0; i < x.r.size(); ++i) {
    if (x.r[i] >= free_radius_m) continue;  // prescribed: outside the FE domain
    const double cx = x.r[i] * std::cos(x.th[i]), cy = x.r[i] * std::sin(x.th[i]);
    const unsigned c = vertex(cx, cy);
    unsigned v[6];  // corners at 30° + 60°·k (faces normal to the lattice directions 0°, ±60°)
    for (int k = 0; k < 6; ++k) {
      const double phi = M_PI / 6 + k * M_PI / 3;
      v[k] = vertex(cx + rv * std::cos(phi), cy + rv * std::sin(phi));
    }
    // Rhombi (centre, v[k−1], v[k], v[k+1]) counter-clockwise, in deal.II's lexicographic order.
    for (int k : {0, 2, 4}) {
      dealii::CellData<2> cell;
      cell.vertices = {c, v[(k + 5) % 6], v[(k + 1) % 6], v[k]};
      cell.material_id = dealii::types::material_id(i);
      cells.push_back(cell);
    }
  }
  tria.create_triangulation(vertices, cells, dealii::SubCellData());
  const double split = 0.5 * (x.a_m + x.b_m);
  for (const auto& cell : tria.active_cell_iterators())
    for (const auto& face : cell->face_iterators())
      if (face->at_boundary())
        face->set_boundary_id(face->center().norm() < split ? kHoleBoundary : kOuterBoundary);
}

/// Refines towards the hole: cells whose centre lies within radii[k]·d of a hole face's centre
/// are refined in step k (the first row's hexagons lie within ~1.6·d, rows 1–3 within ~3.7·d).
void refine_towards_the_hole(dealii::Triangulation<2>& tria, double d,
                             const std::vector<double>& radii_d) {
  std::vector<dealii::Point<2>> hole;
  for (const auto& cell : tria.active_cell_iterators())
    for (const auto& face : cell->face_iterators())
      if (face->at_boundary() && face->boundary_id() == kHoleBoundary)
        hole.push_back(face->center());
  for (double radius_d : radii_d) {
    for (const auto& cell : tria.active_cell_iterators()) {
      const dealii::Point<2> c = cell->center();
      for (const auto& h : hole)
        if (c.distance(h) < radius_d * d) {
          cell->set_refine_flag();
          break;
        }
    }
    tria.execute_coarsening_and_refinement();
  }
}

/// Number of hole faces of the mesh at its coarsest level (one per missing face of the MCA).
int hole_faces(const dealii::Triangulation<2>& tria) {
  int n = 0;
  for (const auto& cell : tria.cell_iterators_on_level(0))
    for (const auto& face : cell->face_iterators())
      n += face->at_boundary() && face->boundary_id() == kHoleBoundary;
  return n;
}

/// FE stresses of one plate per loading: at each free automaton's centre (the average of the
/// cells meeting there; the field is smooth inside a hexagon) and averaged over its hexagon.
struct FeStresses {
  std::vector<std::vector<Stress>> centre, hexagon;  ///< [loading][automaton]
  unsigned dofs = 0;
};

/// Plane-stress elasticity (E, ν) on `tria`, FE_Q(2), one factorisation for all loadings (the
/// same constraint pattern; the exact displacements differ only in the inhomogeneities).
/// `centres[k]`: automaton k's centre (a vertex of its cells). `all_dirichlet`: the exact field
/// on the hole's faces too (the solver's own check).
FeStresses solve(const dealii::Triangulation<2>& tria, const std::vector<KirschField>& loadings,
                 double E_Pa, double nu, const std::vector<dealii::Point<2>>& centres,
                 bool all_dirichlet = false) {
  using namespace dealii;
  const FESystem<2> fe(FE_Q<2>(2), 2);
  DoFHandler<2> dof(tria);
  dof.distribute_dofs(fe);
  const double mu = E_Pa / (2 * (1 + nu)), lambda = 2 * mu * nu / (1 - nu);  // plane stress

  std::vector<AffineConstraints<double>> constraints(loadings.size());
  for (std::size_t l = 0; l < loadings.size(); ++l) {
    DoFTools::make_hanging_node_constraints(dof, constraints[l]);
    const ExactDisplacement u(loadings[l]);
    VectorTools::interpolate_boundary_values(dof, kOuterBoundary, u, constraints[l]);
    if (all_dirichlet)
      VectorTools::interpolate_boundary_values(dof, kHoleBoundary, u, constraints[l]);
    constraints[l].close();
  }
  DynamicSparsityPattern dsp(dof.n_dofs());
  DoFTools::make_sparsity_pattern(dof, dsp, constraints[0], false);
  SparsityPattern sparsity;
  sparsity.copy_from(dsp);
  SparseMatrix<double> K(sparsity);
  std::vector<Vector<double>> rhs(loadings.size(), Vector<double>(dof.n_dofs()));

  const QGauss<2> quadrature(3);
  FEValues<2> fv(fe, quadrature, update_gradients | update_JxW_values);
  const FEValuesExtractors::Vector disp(0);
  const unsigned n = fe.n_dofs_per_cell();
  FullMatrix<double> ke(n, n);
  const Vector<double> no_force(n);  // no body force: the loads are the prescribed displacements
  std::vector<types::global_dof_index> dofs(n);
  for (const auto& cell : dof.active_cell_iterators()) {
    fv.reinit(cell);
    ke = 0;
    for (unsigned q = 0; q < quadrature.size(); ++q)
      for (unsigned i = 0; i < n; ++i) {
        const auto ei = fv[disp].symmetric_gradient(i, q);
        const double di = fv[disp].divergence(i, q);
        for (unsigned j = 0; j < n; ++j)
          ke(i, j) += (2 * mu * (ei * fv[disp].symmetric_gradient(j, q)) +
                       lambda * di * fv[disp].divergence(j, q)) *
                      fv.JxW(q);
      }
    cell->get_dof_indices(dofs);
    constraints[0].distribute_local_to_global(ke, no_force, dofs, K, rhs[0]);
    // The other loadings: the same matrix, their inhomogeneities moved to the right-hand side.
    for (std::size_t l = 1; l < loadings.size(); ++l)
      constraints[l].distribute_local_to_global(no_force, dofs, rhs[l], ke);
  }
  SparseDirectUMFPACK direct;
  direct.initialize(K);

  const auto stress = [&](const SymmetricTensor<2, 2>& e) {
    const double tr = e[0][0] + e[1][1];
    return Stress{2 * mu * e[0][0] + lambda * tr, 2 * mu * e[1][1] + lambda * tr, 2 * mu * e[0][1]};
  };
  std::vector<std::unique_ptr<FEValues<2>>> at_vertex;  // evaluation at a cell's vertex v
  for (unsigned v = 0; v < 4; ++v)
    at_vertex.push_back(std::make_unique<FEValues<2>>(
        fe, Quadrature<2>(GeometryInfo<2>::unit_cell_vertex(v)), update_gradients));
  FeStresses out;
  out.dofs = dof.n_dofs();
  std::vector<SymmetricTensor<2, 2>> eps(quadrature.size()), eps_v(1);
  for (std::size_t l = 0; l < loadings.size(); ++l) {
    Vector<double> u = rhs[l];
    direct.solve(u);
    constraints[l].distribute(u);
    std::vector<Stress> centre(centres.size()), hexagon(centres.size());
    std::vector<int> meeting(centres.size(), 0);
    std::vector<double> area(centres.size(), 0.0);
    for (const auto& cell : dof.active_cell_iterators()) {
      const std::size_t k = cell->material_id();
      fv.reinit(cell);
      fv[disp].get_function_symmetric_gradients(u, eps);
      for (unsigned q = 0; q < quadrature.size(); ++q) {
        const Stress s = stress(eps[q]);
        hexagon[k].xx += s.xx * fv.JxW(q), hexagon[k].yy += s.yy * fv.JxW(q);
        hexagon[k].xy += s.xy * fv.JxW(q), area[k] += fv.JxW(q);
      }
      for (unsigned v = 0; v < 4; ++v) {
        if (cell->vertex(v).distance(centres[k]) > 1e-6 * cell->diameter()) continue;
        at_vertex[v]->reinit(cell);
        (*at_vertex[v])[disp].get_function_symmetric_gradients(u, eps_v);
        const Stress s = stress(eps_v[0]);
        centre[k].xx += s.xx, centre[k].yy += s.yy, centre[k].xy += s.xy, ++meeting[k];
      }
    }
    for (std::size_t k = 0; k < centres.size(); ++k) {
      if (meeting[k] > 0)
        centre[k] = {centre[k].xx / meeting[k], centre[k].yy / meeting[k],
                     centre[k].xy / meeting[k]};
      if (area[k] > 0)
        hexagon[k] = {hexagon[k].xx / area[k], hexagon[k].yy / area[k], hexagon[k].xy / area[k]};
    }
    out.centre.push_back(std::move(centre));
    out.hexagon.push_back(std::move(hexagon));
  }
  return out;
}

/// Worst and RMS |σ_θθ(A) − σ_θθ(B)| / scale over the automata of rows 1, 2, 3 of the harness.
struct RowErrors {
  double max[3] = {0, 0, 0}, rms[3] = {0, 0, 0};
  int count[3] = {0, 0, 0};
};
template <class HoopA, class HoopB>
RowErrors hoop_errors(const HoleProblem::Relaxed& x, double scale_Pa, HoopA a, HoopB b) {
  RowErrors e;
  for (std::size_t i = 0; i < x.r.size(); ++i) {
    const int row = x.row[i];
    if (row < 1 || row > 3 || x.r[i] >= x.b_m) continue;
    const double err = std::abs(a(i) - b(i)) / scale_Pa;
    e.max[row - 1] = std::max(e.max[row - 1], err);
    e.rms[row - 1] += err * err;
    ++e.count[row - 1];
  }
  for (int k = 0; k < 3; ++k) e.rms[k] = std::sqrt(e.rms[k] / std::max(1, e.count[k]));
  return e;
}

/// Largest |σ_θθ| of the smooth field on the hole: the harness's error scale (2P Lamé, 3·S1
/// Kirsch).
double hoop_scale(const KirschField& f) {
  double s = 0;
  for (int k = 0; k < 360; ++k) s = std::max(s, std::abs(f.stress(f.a_m, k * M_PI / 180).tt));
  return s;
}

/// One staircase (hole centre offset from the lattice site, in spacings) at ten automata per
/// radius, both loadings: the MCA (face-corrected and patch-fit) and the FE on the same steps at
/// two refinements.
struct Staircase {
  double off_x_d = 0, off_y_d = 0;
  struct Loading {
    const char* name;
    RowErrors fe_vs_smooth, fe_hex_vs_smooth, face_vs_fe, fit_vs_fe, face_vs_smooth, fit_vs_smooth,
        fe_refined_vs_fe;
    /// The FE with the exact displacement prescribed further out (Measure only): the outer
    /// boundary's effect on the stepped solution, which (1.2) no longer solves exactly.
    RowErrors fe_outer_vs_fe;
    /// First row by linked faces (3, 4, 5): mean signed (σ_θθ − smooth)/scale of the FE and of
    /// the face-corrected MCA, and the count.
    double fe_mean[3] = {0, 0, 0}, face_mean[3] = {0, 0, 0};
    double face_vs_fe_max[3] = {0, 0, 0};  ///< worst |face − FE| / scale per pattern
    /// The code's patch fit (boundary-stress.md §4) fed the FE-stepped stresses at the interior
    /// automata's centres instead of the lattice's tensors, against the smooth field: what the
    /// fit gives with the staircase continuum's data.
    RowErrors fit_on_fe_vs_smooth;
    int pattern_count[3] = {0, 0, 0};
  };
  std::vector<Loading> loadings;
  int hole_faces = 0, missing_faces = 0;
  unsigned dofs_coarse = 0, dofs_fine = 0;
  double seconds = 0;
};

/// Refinement steps, radii in d around the hole's faces (refine_towards_the_hole). The coarse
/// mesh has rhombi of side d/√3 = 0.58·d.
using Steps = std::vector<double>;

/// The test's meshes: rows 1–3 and the hole's neighbourhood (within 2·d of a hole face) at
/// h = 0.29·d, the first row's hexagons (within 1.2·d) at 0.14·d; the check adds one more step
/// there (0.072·d).
const Steps kCoarse = {2.0, 1.2};
const Steps kFine = {2.0, 1.2, 1.2};

/// Steps from the environment (CERMET_FEHOLE_STEPS="2,1.2"), for the measurements of §5.2.
Steps steps_from_env(const char* name, Steps fallback) {
  const char* v = std::getenv(name);
  if (!v) return fallback;
  Steps out;
  for (const char* p = v; *p;) {
    char* end = nullptr;
    out.push_back(std::strtod(p, &end));
    p = *end ? end + 1 : end;
  }
  return out;
}

Staircase run_staircase(double off_x_d, double off_y_d, const Steps& coarse, const Steps& fine,
                        double outer_extra_d = 0) {
  const auto t0 = std::chrono::steady_clock::now();
  Staircase out;
  out.off_x_d = off_x_d, out.off_y_d = off_y_d;
  std::vector<KirschField> fields;
  std::vector<HoleProblem::Relaxed> face, fit;
  for (bool kirsch : {false, true})
    for (auto method : {BoundaryStress::FaceCorrected, BoundaryStress::PatchFit}) {
      HoleProblem hp;
      hp.per_radius = 10;
      if (kirsch) hp.S2_Pa = 0;  // uniaxial remote tension
      hp.boundary_stress = method;
      hp.centre_offset_x_d = off_x_d;
      hp.centre_offset_y_d = off_y_d;
      (method == BoundaryStress::PatchFit ? fit : face).push_back(hp.relax());
    }
  for (const auto& x : face) fields.push_back(x.field);
  const HoleProblem::Relaxed& x = face[0];  // the geometry is the same for all four runs
  const HoleProblem hp;
  for (std::size_t i = 0; i < x.r.size(); ++i)
    if (x.row[i] == 1)
      out.missing_faces += 6 - cermet::mca::test_support::linked_count(*x.model, i);

  std::vector<dealii::Point<2>> centres(x.r.size());
  for (std::size_t i = 0; i < x.r.size(); ++i)
    centres[i] = dealii::Point<2>(x.r[i] * std::cos(x.th[i]), x.r[i] * std::sin(x.th[i]));
  FeStresses fe[2];
  for (int level = 0; level < 2; ++level) {
    dealii::Triangulation<2> tria;
    hexagon_mesh(x, tria);
    if (level == 0) out.hole_faces = hole_faces(tria);
    refine_towards_the_hole(tria, x.d_m, level == 0 ? coarse : fine);
    fe[level] = solve(tria, fields, hp.E_Pa, hp.nu, centres);
  }
  out.dofs_coarse = fe[0].dofs, out.dofs_fine = fe[1].dofs;
  FeStresses fe_outer;
  if (outer_extra_d > 0) {
    dealii::Triangulation<2> tria;
    hexagon_mesh(x, tria, x.b_m + outer_extra_d * x.d_m);
    refine_towards_the_hole(tria, x.d_m, coarse);
    fe_outer = solve(tria, fields, hp.E_Pa, hp.nu, centres);
  }

  for (std::size_t l = 0; l < fields.size(); ++l) {
    const KirschField& f = fields[l];
    const double scale = hoop_scale(f);
    const auto hoop = [&](const Stress& s, std::size_t i) {
      return to_polar(s.xx, s.yy, s.xy, x.th[i]).tt;
    };
    const auto smooth = [&](std::size_t i) { return f.stress(x.r[i], x.th[i]).tt; };
    const auto fe_c = [&](std::size_t i) { return hoop(fe[0].centre[l][i], i); };
    const auto fe_f = [&](std::size_t i) { return hoop(fe[1].centre[l][i], i); };
    const auto fe_h = [&](std::size_t i) { return hoop(fe[0].hexagon[l][i], i); };
    const auto mca = [&](const HoleProblem::Relaxed& r) {
      return [&r](std::size_t i) {
        const auto& a = r.model->automata;
        return to_polar(a.sxx[i], a.syy[i], a.sxy[i], r.th[i]).tt;
      };
    };
    Staircase::Loading L;
    L.name = l == 0 ? "lame" : "kirsch";
    L.fe_vs_smooth = hoop_errors(x, scale, fe_c, smooth);
    L.fe_hex_vs_smooth = hoop_errors(x, scale, fe_h, smooth);
    L.face_vs_fe = hoop_errors(x, scale, mca(face[l]), fe_c);
    L.fit_vs_fe = hoop_errors(x, scale, mca(fit[l]), fe_c);
    L.face_vs_smooth = hoop_errors(x, scale, mca(face[l]), smooth);
    L.fit_vs_smooth = hoop_errors(x, scale, mca(fit[l]), smooth);
    L.fe_refined_vs_fe = hoop_errors(x, scale, fe_f, fe_c);
    if (outer_extra_d > 0)
      L.fe_outer_vs_fe = hoop_errors(
          x, scale, [&](std::size_t i) { return hoop(fe_outer.centre[l][i], i); }, fe_c);
    for (std::size_t i = 0; i < x.r.size(); ++i) {
      const int links = cermet::mca::test_support::linked_count(*x.model, i);
      if (x.row[i] != 1 || links < 3 || links > 5) continue;
      L.fe_mean[links - 3] += (fe_c(i) - smooth(i)) / scale;
      L.face_mean[links - 3] += (mca(face[l])(i) - smooth(i)) / scale;
      ++L.pattern_count[links - 3];
      L.face_vs_fe_max[links - 3] =
          std::max(L.face_vs_fe_max[links - 3], std::abs(mca(face[l])(i) - fe_c(i)) / scale);
    }
    for (int k = 0; k < 3; ++k)
      if (L.pattern_count[k] > 0) {
        L.fe_mean[k] /= L.pattern_count[k];
        L.face_mean[k] /= L.pattern_count[k];
      }
    // The fit on the FE's data: the automata's tensors replaced by the FE-stepped stresses at
    // their centres (the fit reads interior automata only, all of them free, r < b − 2·d).
    {
      auto& a = face[l].model->automata;
      const auto& pairs = face[l].model->pairs;
      for (std::size_t i = 0; i < x.r.size(); ++i)
        if (x.r[i] < x.b_m) {
          const Stress& s = fe[0].centre[l][i];
          a.sxx[i] = s.xx, a.syy[i] = s.yy, a.sxy[i] = s.xy;
        }
      std::vector<std::uint8_t> surface(a.size());
      for (std::size_t k = 0; k < a.size(); ++k)
        surface[k] = cermet::mca::is_surface_automaton(a, pairs, k);
      std::vector<double> fitted(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        fitted[i] = fe_c(i);
        std::vector<cermet::mca::FitWeight> w;
        if (x.row[i] != 1 || !cermet::mca::patch_fit_weights(a, pairs, i, surface.data(), w))
          continue;
        const auto fs = cermet::mca::apply_patch_fit(a, w.data(), w.data() + w.size());
        fitted[i] = to_polar(fs.xx, fs.yy, fs.xy, x.th[i]).tt;
      }
      L.fit_on_fe_vs_smooth = hoop_errors(
          x, scale, [&](std::size_t i) { return fitted[i]; }, smooth);
    }
    out.loadings.push_back(L);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

void print(const Staircase& s) {
  std::printf("staircase @%.2f,%.2f: hole faces %d (MCA missing faces %d), dofs %u / %u, %.1f s\n",
              s.off_x_d, s.off_y_d, s.hole_faces, s.missing_faces, s.dofs_coarse, s.dofs_fine,
              s.seconds);
  const auto line = [](const char* loading, const char* what, const RowErrors& e) {
    std::printf(
        "  %-7s %-22s row1 max %6.2f%% rms %6.2f%% | row2 max %6.2f%% rms %6.2f%% | row3 max "
        "%6.2f%% rms %6.2f%%\n",
        loading, what, 100 * e.max[0], 100 * e.rms[0], 100 * e.max[1], 100 * e.rms[1],
        100 * e.max[2], 100 * e.rms[2]);
  };
  for (const auto& L : s.loadings) {
    line(L.name, "FE-stepped vs smooth", L.fe_vs_smooth);
    line(L.name, "FE-hexagon vs smooth", L.fe_hex_vs_smooth);
    line(L.name, "face vs smooth", L.face_vs_smooth);
    line(L.name, "fit vs smooth", L.fit_vs_smooth);
    line(L.name, "face vs FE-stepped", L.face_vs_fe);
    line(L.name, "fit vs FE-stepped", L.fit_vs_fe);
    line(L.name, "FE refined vs FE", L.fe_refined_vs_fe);
    line(L.name, "fit on FE vs smooth", L.fit_on_fe_vs_smooth);
    line(L.name, "FE outer+ vs FE", L.fe_outer_vs_fe);
    for (int k = 0; k < 3; ++k)
      std::printf(
          "  %-7s first row, %d linked faces (%3d): mean (FE - smooth) %+6.2f%%, "
          "(face - smooth) %+6.2f%%, max |face - FE| %5.2f%%\n",
          L.name, k + 3, L.pattern_count[k], 100 * L.fe_mean[k], 100 * L.face_mean[k],
          100 * L.face_vs_fe_max[k]);
  }
}

}  // namespace

// The FE on the harness's mesh reproduces the smooth field where it is the solution: the exact
// displacement prescribed on the hole's faces too (so the stepped geometry no longer perturbs
// anything) must give the closed-form stresses (1.1) at the automata's centres of rows 1–3. This
// checks the plane-stress constants, the mesh, the sampling and the polar components the
// comparison uses. The error is that of FE_Q(2) on the test's coarse mesh for a field with the
// curvature of a²/r² and a⁴/r⁴, measured 7.0e-5 of the peak hoop stress (Lamé) and 4.0e-4
// (Kirsch); 1e-3 leaves room for a changed mesh and is far below the differences the other test
// measures (tens of per cent), while a wrong constant (plane strain's λ instead of plane
// stress's: ~30 % of the mean stress) or a misplaced sample point (σ_θθ falls by ~10 % per
// spacing) fails it.
TEST(FeSteppedHole, ExactFieldOnEveryFaceIsReproduced) {
  for (bool kirsch : {false, true}) {
    HoleProblem hp;
    hp.per_radius = 10;
    hp.relax_transits = 0;  // the geometry only
    if (kirsch) hp.S2_Pa = 0;
    const auto x = hp.relax();
    dealii::Triangulation<2> tria;
    hexagon_mesh(x, tria);
    refine_towards_the_hole(tria, x.d_m, kCoarse);
    std::vector<dealii::Point<2>> centres(x.r.size());
    for (std::size_t i = 0; i < x.r.size(); ++i)
      centres[i] = dealii::Point<2>(x.r[i] * std::cos(x.th[i]), x.r[i] * std::sin(x.th[i]));
    const FeStresses fe = solve(tria, {x.field}, hp.E_Pa, hp.nu, centres, true);
    const double scale = hoop_scale(x.field);
    double worst = 0;
    for (std::size_t i = 0; i < x.r.size(); ++i) {
      if (x.row[i] < 1 || x.row[i] > 3) continue;
      const Stress& s = fe.centre[0][i];
      const auto got = to_polar(s.xx, s.yy, s.xy, x.th[i]);
      const auto want = x.field.stress(x.r[i], x.th[i]);
      worst = std::max({worst, std::abs(got.rr - want.rr), std::abs(got.tt - want.tt),
                        std::abs(got.rt - want.rt)});
    }
    std::printf("%s: worst |FE - closed form| over rows 1-3 = %.2e of the peak hoop stress\n",
                kirsch ? "kirsch" : "lame", worst / scale);
    EXPECT_LT(worst / scale, 1e-3);
  }
}

// The question of docs/theory/boundary-stress.md §5.2, at ten automata per radius, Lamé and
// Kirsch, the centred hole and one off-centre staircase (0.25, 0.1)·d. All numbers are
// deterministic (the lattice relaxes the same way, UMFPACK is direct); the bounds are the
// measured values (in the comments) plus about three points, so that they hold the finding
// without pinning digits, and fail if the finding changes.
TEST(FeSteppedHole, FirstRowAgainstTheContinuumOfTheSameStaircase) {
  for (const auto& off : {std::pair{0.0, 0.0}, std::pair{0.25, 0.1}}) {
    const Staircase s = run_staircase(off.first, off.second, kCoarse, kFine);
    print(s);
    // The FE's hole is the lattice's: one traction-free face per missing face of the first row.
    EXPECT_EQ(s.hole_faces, s.missing_faces);
    for (const auto& L : s.loadings) {
      SCOPED_TRACE(std::string(L.name) + " @" + std::to_string(off.first) + "," +
                   std::to_string(off.second));
      // Converged: one more refinement step in the first row (h = 0.14·d → 0.072·d) moves the
      // sampled hoop stresses by at most 0.27 % of the peak (measured; a mesh of 0.77 M DoFs,
      // h = d/28 in the first row, gives the worst values of the coarse one within 0.25 points):
      // 0.5 % is the FE's accuracy claimed against differences of tens of per cent.
      EXPECT_LT(L.fe_refined_vs_fe.max[0], 0.005);
      EXPECT_LT(L.fe_refined_vs_fe.max[1], 0.005);
      // (a) The continuum with the staircase is far from the smooth hole in the first row —
      // farther than the MCA (measured 50–65 % worst, 16–27 % RMS, against the face-corrected
      // MCA's 33–45 %): the first row's smooth-hole error is the staircase's.
      EXPECT_GT(L.fe_vs_smooth.max[0], 0.45);
      EXPECT_GT(L.fe_vs_smooth.max[0], L.face_vs_smooth.max[0]);
      // (b) The MCA against the continuum of its own staircase. Face-corrected, first row:
      // measured 30.8 % / 35.2 % (Lamé, centred / off-centre), 24.0 % / 24.4 % (Kirsch) worst.
      EXPECT_LT(L.face_vs_fe.max[0], L.name[0] == 'l' ? 0.38 : 0.275);
      // ... and that difference is the protruding corners' (three linked faces): the automata
      // with four or five linked faces read the stepped continuum to 3.3 % (Lamé), 2.1 % (Kirsch)
      // worst, measured (4.1 % on the staircase (0.5, 0.3)·d of Measure).
      EXPECT_LT(std::max(L.face_vs_fe_max[1], L.face_vs_fe_max[2]), 0.05);
      // The patch fit recovers the smooth field, which this geometry does not carry there:
      // measured 43–56 % off the FE-stepped values (worse than face-corrected).
      EXPECT_GT(L.fit_vs_fe.max[0], L.face_vs_fe.max[0]);
      // Rows 2 and 3: the MCA is the stepped continuum's to 2 % (measured 1.6–2.0 % worst, while
      // both are 5–13 % off the smooth hole): the perturbation the rows behind the first carry is
      // the staircase's, not the lattice's.
      EXPECT_LT(L.face_vs_fe.max[1], 0.025);
      EXPECT_LT(L.face_vs_fe.max[2], 0.015);
      // The code's patch fit fed the stepped continuum's stresses instead of the lattice's has
      // the same error against the smooth hole (measured: worst values within 1.0 point, 8.7 /
      // 12.3 / 18.5 / 14.4 % against the lattice-fed 9.1 / 11.4 / 19.5 / 14.8 %): what limits the
      // fit is the staircase, not the lattice — and even on the continuum's data it misses 5 %.
      EXPECT_NEAR(L.fit_on_fe_vs_smooth.max[0], L.fit_vs_smooth.max[0], 0.02);
      EXPECT_GT(L.fit_on_fe_vs_smooth.max[0], 0.05);
    }
  }
}

// The table of §5.2 (CERMET_BOUNDARY_MEASURE=1; CERMET_FEHOLE_ALL=1 for the four staircases of
// §5.1; CERMET_FEHOLE_COARSE / _FINE="r1,r2,…" for other refinements; CERMET_FEHOLE_OUTER_D=k
// for an FE with the exact displacement prescribed k spacings beyond b, the harness's lattice
// reaching b + 2.5·d).
TEST(FeSteppedHole, Measure) {
  if (!std::getenv("CERMET_BOUNDARY_MEASURE")) GTEST_SKIP() << "set CERMET_BOUNDARY_MEASURE";
  const Steps coarse = steps_from_env("CERMET_FEHOLE_COARSE", kCoarse);
  const Steps fine = steps_from_env("CERMET_FEHOLE_FINE", kFine);
  const double offsets[][2] = {{0, 0}, {0.25, 0.1}, {0.5, 0.3}, {0.37, 0.77}};
  const int count = std::getenv("CERMET_FEHOLE_ALL") ? 4 : 2;
  const char* outer = std::getenv("CERMET_FEHOLE_OUTER_D");  // extra spacings beyond b
  for (int k = 0; k < count; ++k)
    print(run_staircase(offsets[k][0], offsets[k][1], coarse, fine,
                        outer ? std::strtod(outer, nullptr) : 0.0));
}
