#pragma once
// The kinds of failure a run can end with, and the exit codes the command contract gives them
// (docs/theory/file-contract.md §3): bad input -> 2, numerical trouble -> 3, an output that cannot
// be written -> 4.
#include <cstddef>
#include <stdexcept>
#include <string>

namespace cermet::io {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInputError = 2;
inline constexpr int kExitNumericalError = 3;
inline constexpr int kExitOutputError = 4;

/// Bad input: an unreadable file, an unknown key, a wrong type or a value out of range. The message
/// is one line naming the file, the key and the accepted range.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Numerical trouble during a run: NaN, energy blow-up, a time step above the stability limit,
/// no convergence. The message says what happened and where.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output that cannot be written during a run: a full disk, no permission, a file removed
/// underneath. The message names the file and what was being written; nothing is committed.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `text` as one printable line of at most about `max_bytes` bytes: control bytes and bytes that
/// are not UTF-8 are escaped (\n, \t, \xNN), and an overlong text keeps its start and its end
/// with "…" between them (a 1 MB value echoed in a message stays a short line).
std::string printable(const std::string& text, std::size_t max_bytes);

/// The longest message a program prints for one failure.
inline constexpr std::size_t kMaxMessageBytes = 300;

/// "file: key: what (accepted: range)" — the one-line form every input error takes; each part is
/// made printable and bounded, so that the whole stays within kMaxMessageBytes.
std::string input_message(const std::string& file, const std::string& key, const std::string& what,
                          const std::string& accepted = {});

}  // namespace cermet::io
