// Files written so that a failure never leaves a half-written one in place (private to the io
// layer): flush, write to a temporary name, rename over the old file, flush the folder. Each
// returns "" on success or a message that names the file and the reason (errno's text).
#pragma once

#include <string>

namespace thinshell::io_detail {

/// Flush a file (or folder) to disk, so that a rename after it never publishes a file whose data
/// is still only in the page cache.
std::string fsync_path(const std::string &path);
/// Rename tmp over final (after flushing tmp), then flush the folder. On failure tmp is removed.
std::string publish(const std::string &tmp, const std::string &final_path);
/// Write a text file atomically: "<path>.tmp", then rename.
std::string write_text_atomic(const std::string &path, const std::string &text);
/// Create the folder if needed and check that a file can be created in it.
std::string prepare_folder(const std::string &dir);

} // namespace thinshell::io_detail
