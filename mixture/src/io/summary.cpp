#include "cermet/io/summary.hpp"

#include <ctime>

#include "cermet/io/build_info.hpp"

namespace cermet::io {

std::string version_string() {
  const BuildInfo& b = build_info();
  return b.git_commit.empty() ? b.version : b.version + "+" + b.git_commit;
}

nlohmann::json summary_header(const std::string& program, double wall_time_s, int threads) {
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"program", program},   {"version", version_string()}, {"build", to_json(build_info())},
          {"status", "complete"}, {"finished_utc", date},        {"wall_time_s", wall_time_s},
          {"threads", threads}};
}

}  // namespace cermet::io
