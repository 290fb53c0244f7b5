#include "compare/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "cermet/io/errors.hpp"

namespace cermet::compare {

namespace {

std::vector<std::string> split_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) {
    const auto b = cell.find_first_not_of(" \t\r");
    const auto e = cell.find_last_not_of(" \t\r");
    cells.push_back(b == std::string::npos ? std::string() : cell.substr(b, e - b + 1));
  }
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

bool skipped(const std::string& line) {
  const auto b = line.find_first_not_of(" \t\r");
  return b == std::string::npos || line[b] == '#';
}

}  // namespace

Table Table::read_csv(const std::filesystem::path& file) {
  Table t;
  t.file_ = file;
  std::ifstream in(file);
  const auto fail = [&](long line, const std::string& what) {
    throw io::InputError(
        io::input_message(file.string() + (line > 0 ? ":" + std::to_string(line) : ""), "csv", what,
                          "a CSV file with a header line of column names and numeric rows"));
  };
  if (!in) fail(0, "cannot read the file");
  std::string line;
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (skipped(line)) continue;
    t.names_ = split_cells(line);
    break;
  }
  if (t.names_.empty()) fail(line_no, "no header line");
  t.columns_.assign(t.names_.size(), {});
  while (std::getline(in, line)) {
    ++line_no;
    if (skipped(line)) continue;
    const auto cells = split_cells(line);
    if (cells.size() != t.names_.size())
      fail(line_no, std::to_string(cells.size()) + " cells for " + std::to_string(t.names_.size()) +
                        " columns");
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double v = std::numeric_limits<double>::quiet_NaN();
      if (!cells[c].empty()) {
        char* end = nullptr;
        v = std::strtod(cells[c].c_str(), &end);
        if (end == cells[c].c_str() || *end != '\0')
          fail(line_no, "'" + cells[c] + "' in column " + t.names_[c] + " is not a number");
      }
      t.columns_[c].push_back(v);
    }
    ++t.rows_;
  }
  return t;
}

bool Table::has(const std::string& column) const {
  return std::find(names_.begin(), names_.end(), column) != names_.end();
}

const std::vector<double>& Table::column(const std::string& name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end())
    throw io::InputError(io::input_message(file_.string(), "csv", "no column " + name,
                                           "a file written by this version of cermet"));
  return columns_[std::size_t(it - names_.begin())];
}

}  // namespace cermet::compare
