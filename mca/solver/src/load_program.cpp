#include "cermet/mca/load_program.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cermet::mca {

namespace {

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// A whole token as a finite number, or false.
bool to_number(const std::string& token, double& x) {
  if (token.empty()) return false;
  char* end = nullptr;
  x = std::strtod(token.c_str(), &end);
  return end == token.c_str() + token.size() && std::isfinite(x);
}

}  // namespace

std::string load_program_form(const LoadProgramLimits& l, const std::string& unit) {
  return "comma-separated waypoints in [" + number(l.min_waypoint) + ", " + number(l.max_waypoint) +
         "]" + (unit.empty() ? "" : " " + unit) +
         ", 'hold <t> ns|us' (t <= " + number(l.max_hold_s * 1e3) +
         " ms), 'repeat <n>' (n <= " + std::to_string(l.max_repeat) + "), at most " +
         std::to_string(l.max_steps) + " in all";
}

std::string load_program_sequence_form(const LoadProgramLimits& l, const std::string& unit,
                                       const std::string& ramp_key) {
  return "waypoints in [" + number(l.min_waypoint) + ", " + number(l.max_waypoint) + "]" +
         (unit.empty() ? "" : " " + unit) +
         ", each unlike the one before, each move as long as its transitions (" + ramp_key + ")";
}

std::vector<VelocityProgram::Step> parse_load_program(const std::string& text,
                                                      const LoadProgramLimits& l) {
  using Step = VelocityProgram::Step;
  std::vector<Step> out;
  std::size_t block = 0;  // first step of the entries a repeat repeats
  // Entries between commas; an empty one (",," or a trailing comma) is an error below.
  std::vector<std::string> entries(1);
  for (char c : text) {
    if (c == ',')
      entries.emplace_back();
    else
      entries.back().push_back(c);
  }
  int index = 0;
  const auto too_many = [&] {
    if (out.size() > l.max_steps)
      throw std::invalid_argument("more than " + std::to_string(l.max_steps) +
                                  " entries once the repeats are expanded");
  };
  for (std::string entry : entries) {
    ++index;
    entry = trim(entry);
    const std::string where = "entry " + std::to_string(index) + " '" +
                              (entry.size() > 40 ? entry.substr(0, 40) + "..." : entry) + "'";
    std::istringstream words(entry);
    std::vector<std::string> w;
    for (std::string x; words >> x;) w.push_back(x);
    double x = 0;
    if (w.size() == 1 && to_number(w[0], x)) {
      if (!(x >= l.min_waypoint && x <= l.max_waypoint))
        throw std::invalid_argument(where + ": waypoint out of range");
      out.push_back({Step::Kind::Move, x});
    } else if (w.size() == 3 && w[0] == "hold" && to_number(w[1], x) &&
               (w[2] == "ns" || w[2] == "us")) {
      const double seconds = x * (w[2] == "ns" ? 1e-9 : 1e-6);
      if (!(seconds > 0 && seconds <= l.max_hold_s))
        throw std::invalid_argument(where + ": hold out of range");
      out.push_back({Step::Kind::Hold, seconds});
    } else if (w.size() == 2 && w[0] == "repeat" && to_number(w[1], x)) {
      if (!(x >= 1 && x <= double(l.max_repeat) && x == std::floor(x)))
        throw std::invalid_argument(where + ": repeat count out of range");
      if (block == out.size()) throw std::invalid_argument(where + ": nothing to repeat");
      const std::vector<Step> body(out.begin() + long(block), out.end());
      for (long r = 1; r < long(x); ++r) {
        out.insert(out.end(), body.begin(), body.end());
        too_many();
      }
      block = out.size();
    } else {
      throw std::invalid_argument(where + " is not a waypoint, a hold or a repeat");
    }
    too_many();
  }
  bool any_move = false;
  for (const Step& s : out) any_move = any_move || s.kind == Step::Kind::Move;
  if (!any_move) throw std::invalid_argument("no waypoint");
  return out;
}

nlohmann::json program_summary(const VelocityProgram& program, const std::string& text,
                               const std::string& waypoint_key,
                               const std::vector<double>& waypoints) {
  nlohmann::json times = nlohmann::json::array(), holds = nlohmann::json::array();
  for (double t : program.waypoint_times_s()) times.push_back(t * 1e6);
  for (const auto& h : program.holds()) holds.push_back({h.start_s * 1e6, h.end_s * 1e6});
  return {{"text", text},
          {waypoint_key, waypoints},
          {"waypoint_times_us", times},
          {"holds_us", holds},
          {"end_time_us", program.end_time_s() * 1e6}};
}

}  // namespace cermet::mca
