// Durable, never-replacing publication of gyro-capture's files (see
// file_publish.h).
#include "file_publish.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace gyro::capture {
namespace fs = std::filesystem;

int rename_by_link(const fs::path& from, const fs::path& to) {
  if (::link(from.c_str(), to.c_str()) != 0) return errno;
  if (::unlink(from.c_str()) != 0) return errno;
  return 0;
}

int rename_no_replace(const fs::path& from, const fs::path& to) {
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return 0;
  const int err = errno;
  // EINVAL: this filesystem does not know the flag; ENOSYS: nor the kernel.
  if (err == EINVAL || err == ENOSYS) return rename_by_link(from, to);
  return err;
}

Result<void> sync_directory(const fs::path& dir) {
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  const int fd = ::open(d.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) {
    return make_error(Errc::io_error, fmt::format("{}: cannot open the directory to fsync it: {}", d.string(),
                                                  std::strerror(errno)));
  }
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  // EINVAL: a filesystem that cannot fsync a directory (some FUSE, tmpfs
  // before 5.x): nothing more can be done there.
  if (rc != 0 && err != EINVAL) {
    return make_error(Errc::io_error,
                      fmt::format("{}: fsync of the directory failed: {}", d.string(), std::strerror(err)));
  }
  return {};
}

Result<void> publish_no_replace(const fs::path& from, const fs::path& to) {
  const int err = rename_no_replace(from, to);
  if (err == EEXIST) {
    return make_error(Errc::io_error,
                      fmt::format("{}: exists already (made by another process?): not replaced; "
                                  "the data stays in {}",
                                  to.string(), from.string()));
  }
  if (err != 0) {
    return make_error(Errc::io_error, fmt::format("{}: cannot rename to {}: {}", from.string(), to.string(),
                                                  std::strerror(err)));
  }
  return sync_directory(to.parent_path());
}

}  // namespace gyro::capture
