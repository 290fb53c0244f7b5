#include "study/plan.hpp"

#include <algorithm>
#include <cctype>
#include <set>

#include "cermet/io/errors.hpp"
#include "cermet/io/unknown_key.hpp"

namespace cermet::study {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = text.find(',', start);
    out.push_back(
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

/// Keeps letters, digits, '.', '-' and '+'; anything else becomes '_' (folder names stay portable).
std::string safe(const std::string& s) {
  std::string out;
  for (char c : s)
    out +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') ? c : '_';
  return out;
}

}  // namespace

Axis parse_axis(const std::string& option, const std::string& text,
                const io::ParameterSchema& schema) {
  const auto eq = text.find('=');
  const std::string key = trim(text.substr(0, eq));
  if (eq == std::string::npos || key.empty() || key.find('.') == std::string::npos)
    throw io::InputError(io::input_message(option, text, "expected section.key=value1,value2,...",
                                           "e.g. interface.strength_ratio=0.5,1.0,2.5"));
  if (!schema.find(key)) io::throw_unknown_key(schema, key, option, "unknown scene key");
  if (key == "structure.seed")
    throw io::InputError(io::input_message(option, key,
                                           "seeds are varied by --seeds or --seed-list",
                                           "--seeds N or --seed-list 1,2,3"));
  Axis axis{key, split_list(text.substr(eq + 1))};
  std::set<std::string> seen;
  for (const auto& v : axis.values) {
    if (v.empty())
      throw io::InputError(io::input_message(option, key, "empty value in '" + text + "'",
                                             "comma-separated values"));
    if (!seen.insert(v).second)
      throw io::InputError(io::input_message(option, key, "value '" + v + "' given twice"));
  }
  return axis;
}

std::vector<long> parse_seed_list(const std::string& option, const std::string& text) {
  std::vector<long> seeds;
  for (const auto& token : split_list(text)) {
    std::size_t used = 0;
    long seed = -1;
    try {
      seed = std::stol(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || token.empty() || seed < 0)
      throw io::InputError(
          io::input_message(option, token, "not a seed", "integers >= 0, e.g. 1,2,3"));
    if (std::find(seeds.begin(), seeds.end(), seed) != seeds.end())
      throw io::InputError(io::input_message(option, token, "seed given twice"));
    seeds.push_back(seed);
  }
  return seeds;
}

std::string run_dir_name(std::size_t index, std::size_t count, const std::vector<Axis>& axes,
                         const std::vector<std::string>& values, long seed) {
  const std::size_t digits =
      std::max<std::size_t>(3, std::to_string(count > 0 ? count - 1 : 0).size());
  std::string name = std::to_string(index);
  name.insert(0, digits - std::min(digits, name.size()), '0');
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const std::string& key = axes[a].key;
    name += "_" + safe(key.substr(key.rfind('.') + 1)) + "-" + safe(values[a]);
  }
  return name + "_s" + std::to_string(seed);
}

std::vector<PlannedRun> make_plan(const io::ParameterSchema& schema, const PlanRequest& request) {
  for (std::size_t a = 0; a < request.axes.size(); ++a) {
    const std::string& key = request.axes[a].key;
    for (std::size_t b = 0; b < a; ++b)
      if (request.axes[b].key == key)
        throw io::InputError(
            io::input_message("--vary", key, "varied twice", "one --vary per key"));
    for (const auto& ov : request.user_overrides)
      if (trim(ov.substr(0, ov.find('='))) == key)
        throw io::InputError(io::input_message("--vary", key, "also fixed by --set " + ov,
                                               "either --set or --vary"));
  }
  if (request.seeds.empty())
    throw io::InputError(io::input_message("--seed-list", "", "no seeds", "one seed or more"));

  std::size_t count = request.seeds.size();
  for (const auto& axis : request.axes) count *= axis.values.size();
  std::vector<PlannedRun> plan;
  plan.reserve(count);
  std::vector<std::size_t> digit(request.axes.size(), 0);  // odometer over the axes' values
  for (std::size_t combination = 0; combination < count / request.seeds.size(); ++combination) {
    for (long seed : request.seeds) {
      PlannedRun run;
      run.index = plan.size();
      run.seed = seed;
      for (std::size_t a = 0; a < request.axes.size(); ++a) {
        run.values.push_back(request.axes[a].values[digit[a]]);
        run.overrides.push_back(request.axes[a].key + "=" + run.values.back());
      }
      run.overrides.push_back("structure.seed=" + std::to_string(seed));
      run.dir_name = run_dir_name(run.index, count, request.axes, run.values, seed);
      std::vector<std::string> all = request.user_overrides;
      all.insert(all.end(), run.overrides.begin(), run.overrides.end());
      try {
        run.params = io::Parameters::load(schema, request.scene, all);
      } catch (const io::InputError& e) {
        // Name the study option the bad value came from; the loader's message says what is wrong.
        std::string what;
        for (const auto& ov : run.overrides) what += (what.empty() ? "" : " ") + ov;
        throw io::InputError("--vary (" + what + "): " + e.what());
      }
      plan.push_back(std::move(run));
    }
    for (std::size_t a = request.axes.size(); a-- > 0;) {  // last axis fastest
      if (++digit[a] < request.axes[a].values.size()) break;
      digit[a] = 0;
    }
  }
  return plan;
}

}  // namespace cermet::study
