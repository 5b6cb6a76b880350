// The io layer's file utilities (src/io/files.hpp).
#include "files.hpp"

#include "io_detail.hpp"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

namespace thinshell::io_detail {

// Flush a file (or folder) to disk, so that a rename after it never publishes a file whose
// data is still only in the page cache. "" on success.
std::string fsync_path(const std::string &path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return "cannot open '" + path + "' to flush it: " + std::strerror(errno);
  std::string err;
  if (::fsync(fd) != 0 && errno != EINVAL) // EINVAL: a file system without fsync on folders
    err = "cannot flush '" + path + "': " + std::strerror(errno);
  ::close(fd);
  return err;
}

// Rename tmp over final (after flushing tmp), then flush the folder. On failure tmp is removed.
std::string publish(const std::string &tmp, const std::string &final_path) {
  std::string err = fsync_path(tmp);
  if (err.empty() && std::rename(tmp.c_str(), final_path.c_str()) != 0)
    err = "cannot rename '" + tmp + "' to '" + final_path + "': " + std::strerror(errno);
  if (!err.empty()) {
    std::remove(tmp.c_str());
    return err;
  }
  const std::string dir = fs::path(final_path).parent_path().string();
  fsync_path(dir.empty() ? "." : dir); // best effort: the data itself is already safe
  return "";
}

// Publish tmp as final_path and keep final_path's old file as tmp (renameat2 RENAME_EXCHANGE,
// after flushing tmp); exchanged = false where the file system cannot exchange (then tmp is
// renamed over final_path, as publish does). On failure tmp is removed.
std::string exchange_files(const std::string &tmp, const std::string &final_path, bool &exchanged) {
  exchanged = false;
  std::string err = fsync_path(tmp);
  if (!err.empty()) {
    std::remove(tmp.c_str());
    return err;
  }
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, final_path.c_str(), RENAME_EXCHANGE) == 0) {
    exchanged = true;
    const std::string dir = fs::path(final_path).parent_path().string();
    fsync_path(dir.empty() ? "." : dir); // best effort: the data itself is already safe
    return "";
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP && errno != ENOENT) {
    err = "cannot exchange '" + tmp + "' and '" + final_path + "': " + std::strerror(errno);
    std::remove(tmp.c_str());
    return err;
  }
  return publish(tmp, final_path);
}

// Write a text file atomically: "<path>.tmp", then rename. "" on success.
std::string write_text_atomic(const std::string &path, const std::string &text) {
  const std::string tmp = path + ".tmp";
  std::FILE *f = std::fopen(tmp.c_str(), "wb");
  if (!f) return "cannot create '" + tmp + "': " + std::strerror(errno);
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (!wrote || !closed) {
    const std::string reason = std::strerror(wrote ? errno : write_errno);
    std::remove(tmp.c_str());
    return "cannot write '" + tmp + "': " + reason;
  }
  return publish(tmp, path);
}

// Create the folder if needed and check that a file can be created in it. "" on success.
std::string prepare_folder(const std::string &dir) {
  const std::string head = "output folder '" + dir + "' cannot be written: ";
  const std::string tail = "; choose another with -output DIR";
  if (dir.empty()) return head + "the name is empty" + tail;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return head + ec.message() + tail;
  if (!fs::is_directory(dir, ec)) return head + "it exists and is not a folder" + tail;
  const std::string probe =
      join(dir, (".thinshell-write-test-" + std::to_string(getpid())).c_str());
  std::FILE *f = std::fopen(probe.c_str(), "wb");
  if (!f) return head + std::strerror(errno) + tail;
  const bool ok = std::fputc('x', f) != EOF;
  const int put_errno = errno;
  const bool closed = std::fclose(f) == 0;
  const int close_errno = errno;
  std::remove(probe.c_str());
  if (!ok || !closed) return head + std::strerror(ok ? close_errno : put_errno) + tail;
  return "";
}

std::uint64_t free_bytes(const std::string &path) {
  fs::path p = path.empty() ? fs::path(".") : fs::path(path);
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec))
    p = p.parent_path();
  struct statvfs st;
  if (::statvfs(p.empty() ? "." : p.c_str(), &st) != 0)
    return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(st.f_bavail) * static_cast<std::uint64_t>(st.f_frsize);
}

std::uint64_t file_size_limit() {
  struct rlimit rl;
  if (::getrlimit(RLIMIT_FSIZE, &rl) != 0 || rl.rlim_cur == RLIM_INFINITY)
    return std::numeric_limits<std::uint64_t>::max();
  return static_cast<std::uint64_t>(rl.rlim_cur);
}

std::string format_bytes(double bytes) {
  char buf[64];
  if (bytes < 1e4)
    std::snprintf(buf, sizeof buf, "%.0f bytes", bytes);
  else if (bytes < 1e6)
    std::snprintf(buf, sizeof buf, "%.1f kB", bytes / 1e3);
  else if (bytes < 1e9)
    std::snprintf(buf, sizeof buf, "%.1f MB", bytes / 1e6);
  else
    std::snprintf(buf, sizeof buf, "%.2f GB", bytes / 1e9);
  return buf;
}

std::string check_room(const std::string &path, std::uint64_t bytes) {
  return check_room(path, bytes, bytes);
}

std::string check_room(const std::string &path, std::uint64_t file_bytes, std::uint64_t new_bytes) {
  const std::uint64_t limit = file_size_limit(), bytes = new_bytes;
  if (file_bytes > limit)
    return "cannot write '" + path + "': " + std::strerror(EFBIG) + " (it needs about " +
           format_bytes(static_cast<double>(file_bytes)) + ", the file size limit (ulimit -f) is " +
           format_bytes(static_cast<double>(limit)) + ")";
  const std::uint64_t avail = free_bytes(fs::path(path).parent_path().string());
  if (bytes > avail)
    return "cannot write '" + path + "': " + std::strerror(ENOSPC) + " (it needs about " +
           format_bytes(static_cast<double>(bytes)) + ", its file system has " +
           format_bytes(static_cast<double>(avail)) + " free)";
  return "";
}

} // namespace thinshell::io_detail
