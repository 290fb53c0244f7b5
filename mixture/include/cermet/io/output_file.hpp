#pragma once
// Text outputs (CSV, XDMF, JSON) checked where they are written: a stream that could not be opened
// or written (a full disk, no permission) ends the run with io::OutputError (exit 4) instead of a
// silently truncated file in a complete-looking output folder.
#include <filesystem>
#include <ostream>
#include <string>

namespace cermet::io {

/// Flushes `out` and throws OutputError naming `file` if opening or any write failed.
void check_written(std::ostream& out, const std::filesystem::path& file);

/// "FILE: cannot write WHAT[: reason]" with the system's reason when errno names one of the
/// failures a user can cause (no space, no permission, read-only file system, I/O error).
std::string output_message(const std::filesystem::path& file, const std::string& what);

}  // namespace cermet::io
