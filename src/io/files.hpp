// Files written so that a failure never leaves a half-written one in place (private to the io
// layer): flush, write to a temporary name, rename over the old file, flush the folder. Each
// returns "" on success or a message that names the file and the reason (errno's text).
#pragma once

#include <cstdint>
#include <string>

namespace thinshell::io_detail {

/// Flush a file (or folder) to disk, so that a rename after it never publishes a file whose data
/// is still only in the page cache.
std::string fsync_path(const std::string &path);
/// Rename tmp over final (after flushing tmp), then flush the folder. On failure tmp is removed.
std::string publish(const std::string &tmp, const std::string &final_path);
/// Publish tmp as final_path and keep final_path's old file as tmp (flushed, then exchanged
/// atomically); where the file system cannot exchange, publish() instead and exchanged = false.
std::string exchange_files(const std::string &tmp, const std::string &final_path, bool &exchanged);
/// Write a text file atomically: "<path>.tmp", then rename.
std::string write_text_atomic(const std::string &path, const std::string &text);
/// Create the folder if needed and check that a file can be created in it.
std::string prepare_folder(const std::string &dir);
/// The bytes the calling process may still write in `path`'s file system (statvfs' f_bavail of
/// path or of its nearest existing parent folder); UINT64_MAX when unknown.
std::uint64_t free_bytes(const std::string &path);
/// The largest file the calling process may write (RLIMIT_FSIZE); UINT64_MAX without a limit.
std::uint64_t file_size_limit();
/// Check, before writing it, that a new file `path` of about `bytes` bytes fits: in the free
/// space of its file system and under the file size limit. "" when it fits, else a message
/// that names the file, the reason (errno's text: ENOSPC or EFBIG) and the numbers.
std::string check_room(const std::string &path, std::uint64_t bytes);
/// The same for a file that will hold file_bytes, of which new_bytes are not yet on the disk.
std::string check_room(const std::string &path, std::uint64_t file_bytes, std::uint64_t new_bytes);
/// A byte count for messages: "812 bytes", "3.4 MB", "1.25 GB".
std::string format_bytes(double bytes);

} // namespace thinshell::io_detail
