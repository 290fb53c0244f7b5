#pragma once
// The bound-preserving limiter that keeps a cell's equivalent plastic strain ≥ 0 everywhere in
// the cell (docs/theory/fe-output.md §2): the cell's tensor-product polynomial of degree k, given
// by its values at (k + 1)² nodes of the unit square, is written in the Bernstein basis; its
// smallest coefficient bounds it from below and the mean of the coefficients is its cell mean, so
// scaling it towards that mean by θ = mean/(mean − min) makes it non-negative and keeps the mean
// (Zhang and Shu's limiter with the Bernstein bound). Plain C++: no deal.II.
#include <array>
#include <vector>

namespace cermet::fe {

class PositivityLimiter {
 public:
  /// `unit_nodes`: the (k + 1)² nodes (ξ, η) ∈ [0, 1]² where the values are given, in any order
  /// that makes them unisolvent for the tensor-product polynomials of degree k.
  PositivityLimiter(unsigned degree, const std::vector<std::array<double, 2>>& unit_nodes);

  /// Limits the nodal values in place so that the polynomial is ≥ 0 on the whole cell; returns θ
  /// (1 when the polynomial was non-negative already, to round-off, and nothing changed).
  double limit(std::vector<double>& nodal_values) const;

  /// The Bernstein coefficients b_j of the polynomial with these nodal values (j = j_x + (k+1)
  /// j_y).
  std::vector<double> bernstein_coefficients(const std::vector<double>& nodal_values) const;
  /// The polynomial with Bernstein coefficients `b` at (ξ, η).
  double value(const std::vector<double>& b, double xi, double eta) const;

 private:
  unsigned degree_;
  std::size_t count_;
  std::vector<double> to_bernstein_;  ///< count_ × count_, row-major: b = T · nodal values
};

}  // namespace cermet::fe
