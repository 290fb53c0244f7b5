#include "cermet/io/parameters.hpp"

#include "cermet/io/input_file.hpp"
#include "cermet/io/unknown_key.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "cermet/io/errors.hpp"

namespace cermet::io {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

/// Removes a trailing comment: '#' or ';' at the start or after white space.
std::string strip_comment(const std::string& line) {
  for (std::size_t k = 0; k < line.size(); ++k) {
    if ((line[k] == '#' || line[k] == ';') && (k == 0 || line[k - 1] == ' ' || line[k - 1] == '\t'))
      return line.substr(0, k);
  }
  return line;
}

std::string format_number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

std::string range_text(const ParameterSpec& s) {
  if (s.kind == ValueKind::Boolean) return "true or false";
  if (s.kind == ValueKind::Choice) {
    std::string t;
    for (const auto& c : s.choices) t += (t.empty() ? "" : ", ") + c;
    return "one of " + t;
  }
  if (s.kind == ValueKind::Text || s.kind == ValueKind::Path) return {};
  const bool lo = std::isfinite(s.min), hi = std::isfinite(s.max);
  std::string what = s.kind == ValueKind::Integer ? "an integer" : "a number";
  if (s.kind == ValueKind::RealList) what = "a comma-separated list of numbers";
  if (!lo && !hi) return what;
  std::string r = what + " in ";
  r += lo ? (s.min_exclusive ? "(" : "[") + format_number(s.min) : std::string("(-inf");
  r += ", ";
  r += hi ? format_number(s.max) + (s.max_exclusive ? ")" : "]") : std::string("inf)");
  if (!s.unit.empty()) r += " " + s.unit;
  return r;
}

/// The whole of `text` is a finite number. Subnormal values (4.9e-324) are numbers: strtod flags
/// their underflow with ERANGE but returns them (or 0) exactly as written.
bool parse_double(const std::string& text, double& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  const bool underflow = errno == ERANGE && std::abs(out) <= std::numeric_limits<double>::min();
  return (errno == 0 || underflow) && end == text.c_str() + text.size() && std::isfinite(out);
}

/// The whole of `text` is written as a number, although it may not fit a double or a long
/// (1e999, 99999999999999999999): such a value is out of range rather than not a number.
bool looks_numeric(const std::string& text) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && !std::isnan(v);
}

/// Levenshtein distance (insertions, deletions, substitutions), for "did you mean".
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

/// The candidate nearest to `word`, if it is near enough to be a typo of it (at most a third of
/// the word's letters wrong, at least 2 allowed); empty otherwise.
std::string nearest(const std::string& word, const std::vector<std::string>& candidates) {
  // Words far longer than any key are not typos (and would cost a long distance computation).
  if (word.size() > 200) return {};
  const std::size_t allowed = std::max<std::size_t>(2, word.size() / 3);
  std::string best;
  std::size_t best_d = allowed + 1;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

bool parse_long(const std::string& text, long& out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtol(text.c_str(), &end, 10);
  return errno == 0 && end == text.c_str() + text.size();
}

bool parse_bool(const std::string& text, bool& out) {
  std::string t = text;
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
  if (t == "true" || t == "yes" || t == "on" || t == "1") return out = true, true;
  if (t == "false" || t == "no" || t == "off" || t == "0") return out = false, true;
  return false;
}

bool in_range(const ParameterSpec& s, double v) {
  if (s.min_exclusive ? !(v > s.min) : !(v >= s.min)) return false;
  if (s.max_exclusive ? !(v < s.max) : !(v <= s.max)) return false;
  return true;
}

}  // namespace

std::vector<double> parse_real_list(const std::string& text) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string token;
  while (std::getline(ss, token, ',')) {
    token = trim(token);
    if (token.empty()) continue;
    double v = 0;
    if (!parse_double(token, v)) throw std::invalid_argument("not a number: '" + token + "'");
    out.push_back(v);
  }
  return out;
}

void throw_unknown_key(const ParameterSchema& schema, const std::string& key,
                       const std::string& origin, const std::string& what) {
  const std::string sec = key.substr(0, key.find('.'));
  std::string known, all_sections;
  std::vector<std::string> keys, sections;
  for (const auto& [k, s] : schema.specs()) {
    keys.push_back(k);
    const std::string ks = k.substr(0, k.find('.'));
    if (sections.empty() || sections.back() != ks) {
      sections.push_back(ks);
      all_sections += (all_sections.empty() ? "" : ", ") + ks;
    }
    if (k.compare(0, sec.size() + 1, sec + ".") == 0) known += (known.empty() ? "" : ", ") + k;
  }
  if (known.empty()) {
    const std::string near = nearest(sec, sections);
    throw InputError(input_message(
        origin, key,
        "unknown section [" + sec + "]" + (near.empty() ? "" : "; did you mean [" + near + "]?"),
        "sections: " + all_sections));
  }
  const std::string near = nearest(key, keys);
  throw InputError(input_message(origin, key,
                                 what + (near.empty() ? "" : "; did you mean " + near + "?"),
                                 "keys of [" + sec + "]: " + known));
}

// ---------------------------------------------------------------------------- ParameterSchema --

ParameterSpec& ParameterSchema::add(ParameterSpec spec) {
  last_key_ = spec.key;
  auto& slot = specs_[spec.key];
  slot = std::move(spec);
  return slot;
}

ParameterSchema& ParameterSchema::real(const std::string& key, double default_value, double min,
                                       double max, const std::string& unit, const std::string& help,
                                       bool min_exclusive, bool max_exclusive) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Real;
  s.default_value = format_number(default_value);
  s.min = min;
  s.max = max;
  s.min_exclusive = min_exclusive;
  s.max_exclusive = max_exclusive;
  s.unit = unit;
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::integer(const std::string& key, long default_value, long min,
                                          long max, const std::string& help) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Integer;
  s.default_value = std::to_string(default_value);
  s.min = static_cast<double>(min);
  s.max = static_cast<double>(max);
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::boolean(const std::string& key, bool default_value,
                                          const std::string& help) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Boolean;
  s.default_value = default_value ? "true" : "false";
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::text(const std::string& key, const std::string& default_value,
                                       const std::string& help) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Text;
  s.default_value = default_value;
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::choice(const std::string& key, const std::string& default_value,
                                         const std::vector<std::string>& choices,
                                         const std::string& help) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Choice;
  s.default_value = default_value;
  s.choices = choices;
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::path(const std::string& key, const std::string& default_value,
                                       const std::string& help, bool optional) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::Path;
  s.default_value = default_value;
  s.help = help;
  s.optional = optional;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::real_list(const std::string& key,
                                            const std::string& default_value, double min,
                                            double max, const std::string& unit,
                                            const std::string& help) {
  ParameterSpec s;
  s.key = key;
  s.kind = ValueKind::RealList;
  s.default_value = default_value;
  s.min = min;
  s.max = max;
  s.unit = unit;
  s.help = help;
  add(std::move(s));
  return *this;
}

ParameterSchema& ParameterSchema::optional() {
  auto it = specs_.find(last_key_);
  if (it != specs_.end()) {
    it->second.optional = true;
    it->second.default_value.clear();
  }
  return *this;
}

const ParameterSpec* ParameterSchema::find(const std::string& key) const {
  auto it = specs_.find(key);
  return it == specs_.end() ? nullptr : &it->second;
}

std::string ParameterSchema::describe() const {
  std::ostringstream os;
  std::string section;
  for (const auto& [key, s] : specs_) {
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) {
      os << "\n[" << sec << "]\n";
      section = sec;
    }
    os << "  " << key.substr(dot + 1) << " = "
       << (s.default_value.empty() ? "(none)" : s.default_value);
    const std::string r = range_text(s);
    if (!r.empty()) os << "    ; " << r;
    os << "\n      " << s.help << "\n";
  }
  return os.str();
}

// --------------------------------------------------------------------------------- Parameters --

void Parameters::set(const std::string& key, const std::string& text, const std::string& origin,
                     const std::filesystem::path& base_dir) {
  const ParameterSpec* spec = schema_.find(key);
  if (!spec) throw_unknown_key(schema_, key, origin);
  values_[key] = Value{text, origin, base_dir};
}

Parameters Parameters::parse(const ParameterSchema& schema, const std::string& ini_text,
                             const std::string& origin, const std::vector<std::string>& overrides) {
  Parameters p;
  p.schema_ = schema;
  const std::filesystem::path base =
      origin.empty() ? std::filesystem::current_path()
                     : std::filesystem::absolute(std::filesystem::path(origin)).parent_path();
  // A UTF-8 byte-order mark (what some editors put first) is not part of line 1.
  const bool bom = ini_text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  std::istringstream in(bom ? ini_text.substr(3) : ini_text);
  std::string line, section;
  int line_no = 0;
  std::map<std::string, int> seen;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string where = origin + ":" + std::to_string(line_no);
    line = trim(strip_comment(line));
    if (line.empty()) continue;
    if (line.front() == '[') {
      if (line.back() != ']' || line.size() < 3)
        throw InputError(
            input_message(where, "", "malformed section header '" + line + "'", "[section]"));
      section = trim(line.substr(1, line.size() - 2));
      continue;
    }
    const auto eq = line.find('=');
    if (eq == std::string::npos)
      throw InputError(input_message(where, "", "expected 'key = value', got '" + line + "'"));
    if (section.empty())
      throw InputError(input_message(where, trim(line.substr(0, eq)), "key outside any [section]"));
    const std::string key = section + "." + trim(line.substr(0, eq));
    if (seen.count(key))
      throw InputError(input_message(
          where, key, "given twice (first at line " + std::to_string(seen[key]) + ")"));
    seen[key] = line_no;
    p.set(key, trim(line.substr(eq + 1)), where, base);
  }
  for (const auto& ov : overrides) {
    const auto eq = ov.find('=');
    if (eq == std::string::npos || ov.find('.') == std::string::npos || ov.find('.') > eq)
      throw InputError(input_message("--set", ov, "expected section.key=value"));
    p.set(trim(ov.substr(0, eq)), trim(ov.substr(eq + 1)), "--set",
          std::filesystem::current_path());
  }
  p.validate_all();
  return p;
}

Parameters Parameters::load(const ParameterSchema& schema, const std::filesystem::path& scene_file,
                            const std::vector<std::string>& overrides, const std::string& where,
                            const std::string& key) {
  std::string text;
  if (!scene_file.empty())
    text = read_input_text(scene_file, where.empty() ? scene_file.string() : where, key,
                           "an INI file", kMaxTextInputBytes);
  Parameters p = parse(schema, text, scene_file.string(), overrides);
  p.scene_file_ = scene_file;
  return p;
}

void Parameters::validate_all() const {
  for (const auto& entry : values_) {
    // Named references, not structured bindings: C++17 lambdas may not capture bindings (clang
    // refuses them).
    const std::string& key = entry.first;
    const auto& v = entry.second;
    const ParameterSpec& s = *schema_.find(key);
    const auto bad = [&](const std::string& what) {
      throw InputError(input_message(v.origin, key, what, range_text(s)));
    };
    switch (s.kind) {
      case ValueKind::Real: {
        double x = 0;
        if (!parse_double(v.text, x))
          bad(looks_numeric(v.text) ? v.text + " is out of range"
                                    : "'" + v.text + "' is not a number");
        if (!in_range(s, x)) bad(v.text + " is out of range");
        break;
      }
      case ValueKind::Integer: {
        long x = 0;
        if (!parse_long(v.text, x))
          bad(looks_numeric(v.text) && v.text.find_first_of(".eE") == std::string::npos
                  ? v.text + " is out of range"
                  : "'" + v.text + "' is not an integer");
        if (!in_range(s, static_cast<double>(x))) bad(v.text + " is out of range");
        break;
      }
      case ValueKind::Boolean: {
        bool b = false;
        if (!parse_bool(v.text, b)) bad("'" + v.text + "' is not a boolean");
        break;
      }
      case ValueKind::Choice:
        if (std::find(s.choices.begin(), s.choices.end(), v.text) == s.choices.end())
          bad("'" + v.text + "' is not a valid choice");
        break;
      case ValueKind::RealList: {
        std::vector<double> xs;
        try {
          xs = parse_real_list(v.text);
        } catch (const std::invalid_argument& e) {
          bad(e.what());
        }
        if (xs.empty()) bad("empty list");
        for (double x : xs)
          if (!in_range(s, x)) bad(format_number(x) + " is out of range");
        break;
      }
      case ValueKind::Text:
      case ValueKind::Path:
        if (v.text.empty() && !s.optional) bad("empty value");
        break;
    }
  }
}

const std::string& Parameters::raw(const std::string& key) const {
  const ParameterSpec* s = schema_.find(key);
  if (!s) throw std::logic_error("cermet: parameter '" + key + "' was never declared");
  auto it = values_.find(key);
  if (it != values_.end()) return it->second.text;
  if (s->default_value.empty())
    throw InputError(
        input_message(scene_file_.string(), key, "required key is missing", range_text(*s)));
  return s->default_value;
}

bool Parameters::has(const std::string& key) const {
  const ParameterSpec* s = schema_.find(key);
  return s && (values_.count(key) || !s->default_value.empty());
}

double Parameters::real(const std::string& key) const {
  double x = 0;
  parse_double(raw(key), x);
  return x;
}

long Parameters::integer(const std::string& key) const {
  long x = 0;
  parse_long(raw(key), x);
  return x;
}

bool Parameters::boolean(const std::string& key) const {
  bool b = false;
  parse_bool(raw(key), b);
  return b;
}

std::string Parameters::text(const std::string& key) const { return raw(key); }

// data_dir() is in install_paths.cpp, beside the other installed-or-source-tree folders.

std::filesystem::path Parameters::path(const std::string& key) const {
  const std::string& text = raw(key);
  if (text.rfind("@data/", 0) == 0) return (data_dir() / text.substr(6)).lexically_normal();
  std::filesystem::path p = text;
  if (p.is_absolute()) return p;
  auto it = values_.find(key);
  // Defaults are relative to the project's data folder layout: resolve them against the scene's
  // directory too, which is what a scene shipped in data/scenes/ expects.
  const std::filesystem::path base =
      it != values_.end()
          ? it->second.base_dir
          : (scene_file_.empty() ? std::filesystem::current_path()
                                 : std::filesystem::absolute(scene_file_).parent_path());
  return (base / p).lexically_normal();
}

std::vector<double> Parameters::real_list(const std::string& key) const {
  return parse_real_list(raw(key));
}

std::string Parameters::origin(const std::string& key) const {
  auto it = values_.find(key);
  return it == values_.end() ? std::string("default") : it->second.origin;
}

void Parameters::fail(const std::string& key, const std::string& what,
                      const std::string& accepted) const {
  const ParameterSpec* s = schema_.find(key);
  throw InputError(
      input_message(origin(key) == "default" ? scene_file_.string() + " (default)" : origin(key),
                    key, what, accepted.empty() && s ? range_text(*s) : accepted));
}

nlohmann::json Parameters::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, s] : schema_.specs()) {
    if (!has(key)) continue;
    const auto dot = key.find('.');
    nlohmann::json entry;
    switch (s.kind) {
      case ValueKind::Real:
        entry["value"] = real(key);
        break;
      case ValueKind::Integer:
        entry["value"] = integer(key);
        break;
      case ValueKind::Boolean:
        entry["value"] = boolean(key);
        break;
      case ValueKind::RealList:
        entry["value"] = real_list(key);
        break;
      case ValueKind::Path:
        entry["value"] = path(key).string();
        break;
      default:
        entry["value"] = text(key);
    }
    if (!s.unit.empty()) entry["unit"] = s.unit;
    entry["origin"] = origin(key);
    j[key.substr(0, dot)][key.substr(dot + 1)] = entry;
  }
  return j;
}

std::string Parameters::to_ini() const {
  std::ostringstream os;
  std::string section;
  for (const auto& [key, s] : schema_.specs()) {
    if (!has(key)) continue;
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) {
      os << (section.empty() ? "" : "\n") << "[" << sec << "]\n";
      section = sec;
    }
    os << key.substr(dot + 1) << " = "
       << (s.kind == ValueKind::Path ? path(key).string() : raw(key));
    if (!s.unit.empty()) os << "  # " << s.unit;
    os << "\n";
  }
  return os.str();
}

std::string Parameters::canonical(const std::vector<std::string>& section_prefixes) const {
  std::ostringstream os;
  for (const auto& entry : schema_.specs()) {
    const std::string& key = entry.first;
    const auto& s = entry.second;
    const bool wanted =
        section_prefixes.empty() ||
        std::any_of(section_prefixes.begin(), section_prefixes.end(),
                    [&](const std::string& p) { return key.compare(0, p.size(), p) == 0; });
    if (!wanted || !has(key)) continue;
    os << key << "=" << (s.kind == ValueKind::Path ? path(key).string() : raw(key)) << "\n";
  }
  return os.str();
}

}  // namespace cermet::io
