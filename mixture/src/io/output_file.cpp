#include "cermet/io/output_file.hpp"

#include <cerrno>
#include <cstring>

#include "cermet/io/errors.hpp"

namespace cermet::io {

std::string output_message(const std::filesystem::path& file, const std::string& what) {
  std::string msg = file.string() + ": cannot write " + what;
  // Only the reasons a user can act on; errno may hold a stale value from an earlier probe.
  const int e = errno;
  if (e == ENOSPC || e == EDQUOT || e == EACCES || e == EPERM || e == EROFS || e == EIO ||
      e == EFBIG)
    msg += std::string(": ") + std::strerror(e);
  return msg;
}

void check_written(std::ostream& out, const std::filesystem::path& file) {
  out.flush();
  if (!out) throw OutputError(output_message(file, "the file"));
}

}  // namespace cermet::io
