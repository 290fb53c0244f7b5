// Neighbour lists of the contact stages (neighbour_lists.hpp).
#include "neighbour_lists.hpp"

#include <algorithm>
#include <cmath>

namespace cermet::mca::stages {

void update_cylinder_candidates(RigidCylinder& cyl, const AutomatonArrays& a, double d,
                                double skin_m) {
  const double lim = cyl.radius_m + 0.5 * d + skin_m;
  std::vector<std::uint32_t> cand;
  std::vector<double> tau;
  std::size_t old = 0;
  // A cylinder with a surface list touches only those automata (in id order, as the list); a
  // load patch those of them within its half-width (plus the skin) along its tangent.
  const bool listed = !cyl.surface.empty();
  const bool patch = cyl.law == CylinderContactLaw::LoadPatch;
  const double reach_t = cyl.patch_half_width_m + skin_m;
  const std::size_t count = listed ? cyl.surface.size() : a.size();
  for (std::size_t s = 0; s < count; ++s) {
    const std::size_t i = listed ? cyl.surface[s] : s;
    const double X = a.ref_x[i] + a.ux[i] - cyl.centre_x_m,
                 Y = a.ref_y[i] + a.uy[i] - cyl.centre_y_m;
    if (patch ? std::abs(-cyl.inward_y * X + cyl.inward_x * Y) > reach_t
              : X * X + Y * Y > lim * lim)
      continue;
    while (old < cyl.candidates.size() && cyl.candidates[old] < i) ++old;
    cand.push_back(std::uint32_t(i));
    tau.push_back(old < cyl.candidates.size() && cyl.candidates[old] == i ? cyl.candidate_tau[old]
                                                                          : 0.0);
  }
  cyl.candidates = std::move(cand);
  cyl.candidate_tau = std::move(tau);
}

namespace {

/// Automata binned in square cells of side `reach` over their bounding box (CSR by cell).
struct CellGrid {
  double xmin = 1e300, ymin = 1e300;
  int cx = 1, cy = 1;
  std::vector<std::uint32_t> head, members, cell_of;

  CellGrid(const AutomatonArrays& a, double reach) {
    const std::size_t n = a.size();
    double xmax = -1e300, ymax = -1e300;
    for (std::size_t i = 0; i < n; ++i) {
      const double x = a.ref_x[i] + a.ux[i], y = a.ref_y[i] + a.uy[i];
      xmin = std::min(xmin, x);
      xmax = std::max(xmax, x);
      ymin = std::min(ymin, y);
      ymax = std::max(ymax, y);
    }
    cx = std::max(1, int((xmax - xmin) / reach) + 1);
    cy = std::max(1, int((ymax - ymin) / reach) + 1);
    head.assign(std::size_t(cx) * cy + 1, 0);
    members.resize(n);
    cell_of.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const int ix = std::min(cx - 1, int((a.ref_x[i] + a.ux[i] - xmin) / reach));
      const int iy = std::min(cy - 1, int((a.ref_y[i] + a.uy[i] - ymin) / reach));
      cell_of[i] = std::uint32_t(iy * cx + ix);
      head[cell_of[i] + 1]++;
    }
    for (std::size_t c = 0; c + 1 < head.size(); ++c) head[c + 1] += head[c];
    std::vector<std::uint32_t> fill(head.begin(), head.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[cell_of[i]]++] = std::uint32_t(i);
  }
};

bool lattice_neighbours(const AutomatonArrays& a, const PairArrays& p, std::uint32_t i,
                        std::uint32_t j) {
  for (std::uint32_t s = a.slot_begin[i]; s < a.slot_begin[i + 1]; ++s) {
    const std::uint32_t k = a.slots[s] & kSlotIndexMask;
    if (p.i[k] == j || p.j[k] == j) return true;
  }
  return false;
}

}  // namespace

ContactArrays find_contacts(const AutomatonArrays& a, const PairArrays& p, const ContactArrays& old,
                            double reach) {
  const std::size_t n = a.size();
  const CellGrid grid(a, reach);
  ContactArrays fresh;
  std::size_t o = 0;
  std::vector<std::uint32_t> found;
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = a.ref_x[i] + a.ux[i], yi = a.ref_y[i] + a.uy[i];
    const int ix = int(grid.cell_of[i] % std::uint32_t(grid.cx));
    const int iy = int(grid.cell_of[i] / std::uint32_t(grid.cx));
    found.clear();
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int jx = ix + dx, jy = iy + dy;
        if (jx < 0 || jy < 0 || jx >= grid.cx || jy >= grid.cy) continue;
        const std::size_t cell = std::size_t(jy) * grid.cx + jx;
        for (std::uint32_t s = grid.head[cell]; s < grid.head[cell + 1]; ++s) {
          const std::uint32_t j = grid.members[s];
          if (j <= i) continue;
          const double ex = a.ref_x[j] + a.ux[j] - xi, ey = a.ref_y[j] + a.uy[j] - yi;
          if (ex * ex + ey * ey < reach * reach) found.push_back(j);
        }
      }
    std::sort(found.begin(), found.end());
    for (const std::uint32_t j : found) {
      if (lattice_neighbours(a, p, std::uint32_t(i), j)) continue;
      while (o < old.size() && (old.i[o] < i || (old.i[o] == i && old.j[o] < j))) ++o;
      fresh.i.push_back(std::uint32_t(i));
      fresh.j.push_back(j);
      fresh.tau.push_back(o < old.size() && old.i[o] == i && old.j[o] == j ? old.tau[o] : 0.0);
    }
  }
  const std::size_t nc = fresh.size();
  fresh.fx.assign(nc, 0.0);
  fresh.fy.assign(nc, 0.0);
  fresh.torque.assign(nc, 0.0);
  fresh.energy.assign(nc, 0.0);
  fresh.slot_begin.assign(n + 1, 0);
  for (std::size_t c = 0; c < nc; ++c) {
    fresh.slot_begin[fresh.i[c] + 1]++;
    fresh.slot_begin[fresh.j[c] + 1]++;
  }
  for (std::size_t i = 0; i < n; ++i) fresh.slot_begin[i + 1] += fresh.slot_begin[i];
  fresh.slots.assign(fresh.slot_begin[n], 0);
  std::vector<std::uint32_t> pos(fresh.slot_begin.begin(), fresh.slot_begin.end() - 1);
  for (std::size_t c = 0; c < nc; ++c) {
    fresh.slots[pos[fresh.i[c]]++] = std::uint32_t(c);
    fresh.slots[pos[fresh.j[c]]++] = std::uint32_t(c) | kSlotIsJ;
  }
  return fresh;
}

}  // namespace cermet::mca::stages
