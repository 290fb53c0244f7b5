#include "pipeline/scene_text.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "cermet/io/input_file.hpp"

namespace cermet::pipeline {

namespace {

/// key=value lines (Parameters::canonical) → map.
std::map<std::string, std::string> parse_lines(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    out[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return out;
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace

std::string program_scene(const io::Parameters& params, const io::ParameterSchema& program,
                          const Overrides& overrides, const std::string& header_comment) {
  std::map<std::string, std::string> values;
  for (const auto& [key, value] : parse_lines(params.canonical({})))
    if (program.find(key)) values[key] = value;
  for (const auto& [key, value] : overrides) {
    if (!program.find(key))
      throw std::logic_error("program_scene: override of undeclared key " + key);
    if (value)
      values[key] = *value;
    else
      values.erase(key);
  }
  std::ostringstream os;
  std::istringstream header(header_comment);
  for (std::string line; std::getline(header, line);) os << "# " << line << "\n";
  std::string section;
  for (const auto& [key, value] : values) {  // map order: sections stay together
    const auto dot = key.find('.');
    const std::string sec = key.substr(0, dot);
    if (sec != section) {
      os << "\n[" << sec << "]\n";
      section = sec;
    }
    os << key.substr(dot + 1) << " = " << value << "\n";
  }
  return os.str();
}

std::string hash_text(const std::string& text) { return hex(fnv1a(text)); }

std::string hash_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return "missing";
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return hex(fnv1a(bytes.str()));
}

std::string scene_hash(const std::string& scene_text, const io::ParameterSchema& program,
                       const std::filesystem::path& made_under) {
  const std::string own = std::filesystem::absolute(made_under).lexically_normal().string();
  std::uint64_t h = fnv1a(scene_text);
  std::istringstream in(scene_text);
  std::string section;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.find(']') - 1);
      continue;
    }
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const auto* spec = program.find(section + "." + line.substr(0, eq));
    if (!spec || spec->kind != io::ValueKind::Path) continue;
    const std::string name = line.substr(eq + 3);
    if (!own.empty() && name.compare(0, own.size(), own) == 0) continue;
    // Only regular files of input size are hashed: the program itself reports a missing,
    // special or oversized file (io/input_file.hpp); its name is in the text already.
    std::error_code ec;
    if (!std::filesystem::is_regular_file(name, ec) ||
        std::filesystem::file_size(name, ec) > io::kMaxTextInputBytes || ec)
      continue;
    std::ifstream file(name, std::ios::binary);
    if (!file) continue;
    const std::string content((std::istreambuf_iterator<char>(file)),
                              std::istreambuf_iterator<char>());
    h = fnv1a(content, h);
  }
  return hex(h);
}

}  // namespace cermet::pipeline
