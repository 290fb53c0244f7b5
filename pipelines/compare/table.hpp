#pragma once
// The CSV files the solvers write (MCA series.csv and stress_at_comparison_angle.csv, FE grid.csv,
// samples.csv, load_curve.csv, rve_curve.csv) read as numeric tables with named columns, so that
// the comparison depends on the column names of the file contract and not on their order.
#include <filesystem>
#include <string>
#include <vector>

namespace cermet::compare {

class Table {
 public:
  /// Reads `file`: lines starting with '#' and blank lines are skipped, the first other line is
  /// the header, every later line a row of numbers (an empty cell reads as NaN). Throws
  /// io::InputError naming the file and line when the file is missing or a cell is not a number.
  static Table read_csv(const std::filesystem::path& file);

  bool has(const std::string& column) const;
  /// The column's values; throws io::InputError naming the file when it is missing.
  const std::vector<double>& column(const std::string& name) const;
  std::size_t rows() const { return rows_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
  std::size_t rows_ = 0;
};

}  // namespace cermet::compare
