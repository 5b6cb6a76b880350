// The thinshell program: parse the case, set up, solve, write. main() only calls run().
#pragma once

namespace thinshell {

/// The whole program; returns the process exit status (0 success, 1 failed solve or internal
/// error, 2 bad input).
int run(int argc, char **argv);

} // namespace thinshell
