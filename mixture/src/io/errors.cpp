#include "cermet/io/errors.hpp"

#include <cstdio>

namespace cermet::io {

namespace {

/// Length of the valid UTF-8 sequence starting at s[k], or 0 if there is none (a stray
/// continuation byte, an overlong or truncated sequence).
std::size_t utf8_length(const std::string& s, std::size_t k) {
  const auto b = static_cast<unsigned char>(s[k]);
  std::size_t n = b >= 0xF0 && b <= 0xF4 ? 4 : b >= 0xE0 ? 3 : b >= 0xC2 && b < 0xE0 ? 2 : 0;
  if (b >= 0xF5) n = 0;
  if (n == 0 || k + n > s.size()) return 0;
  for (std::size_t j = 1; j < n; ++j)
    if ((static_cast<unsigned char>(s[k + j]) & 0xC0) != 0x80) return 0;
  return n;
}

/// Escapes control bytes and bytes outside valid UTF-8; keeps the rest.
std::string escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size();) {
    const auto b = static_cast<unsigned char>(text[k]);
    if (b >= 0x20 && b < 0x7F) {
      out.push_back(char(b));
      ++k;
      continue;
    }
    if (b >= 0x80) {
      if (const std::size_t n = utf8_length(text, k)) {
        out.append(text, k, n);
        k += n;
        continue;
      }
    }
    if (b == '\n') {
      out += "\\n";
    } else if (b == '\t') {
      out += "\\t";
    } else if (b == '\r') {
      out += "\\r";
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", unsigned(b));
      out += buf;
    }
    ++k;
  }
  return out;
}

/// Moves `k` back to the start of a UTF-8 character.
std::size_t char_start(const std::string& s, std::size_t k) {
  while (k > 0 && k < s.size() && (static_cast<unsigned char>(s[k]) & 0xC0) == 0x80) --k;
  return k;
}

}  // namespace

std::string printable(const std::string& text, std::size_t max_bytes) {
  // Escaped first, so the bound holds for what is printed (a cut through an ASCII escape leaves
  // a printable fragment; char_start keeps UTF-8 characters whole).
  const std::string e = escaped(text);
  static const std::string kEllipsis = "\u2026";
  if (e.size() <= max_bytes || max_bytes < 16) return e;
  // Keep two thirds of the room for the start (what the text is) and one third for the end
  // (often what is wrong with it: "... is not a number").
  const std::size_t room = max_bytes - kEllipsis.size();
  const std::size_t head = char_start(e, room * 2 / 3);
  const std::size_t tail = char_start(e, e.size() - (room - room * 2 / 3));
  return e.substr(0, head) + kEllipsis + e.substr(tail);
}

std::string input_message(const std::string& file, const std::string& key, const std::string& what,
                          const std::string& accepted) {
  // Budgets of the parts: together with the program's prefix the line stays near
  // kMaxMessageBytes; the caller's final cap (cli::run_program) guarantees it.
  std::string msg = file.empty() ? std::string("input") : printable(file, 96);
  if (!key.empty()) msg += ": " + printable(key, 64);
  msg += ": " + printable(what, 120);
  if (!accepted.empty()) msg += " (accepted: " + printable(accepted, 120) + ")";
  return msg;
}

}  // namespace cermet::io
