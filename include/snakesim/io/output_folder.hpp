#pragma once
/// Output folders checked before anything runs: the name is bounded, the
/// folder is created and a file is written in it and removed again, so that a
/// run never simulates for minutes only to fail writing its results.
#include <cstddef>
#include <string>

namespace snakesim {

/// Longest name of one path component (B), as on Linux file systems (NAME_MAX).
constexpr std::size_t kMaxFileNameBytes = 255;
/// Longest output folder path (B): PATH_MAX (4096) less room for the file
/// names written in it (trajectory.csv.tmp.PID.N and the like).
constexpr std::size_t kMaxOutputPathBytes = 4096 - 128;

/// Checks `dir` (given by command-line option `option`, e.g. "--out"),
/// creates it with its parents, and probes that a file can be written there.
/// Throws InputError("OPTION: what") for an empty or too long name, a path
/// through or to a file, or a folder that cannot be created or written; then
/// the folders it created are removed again (nothing is left behind).
void prepareOutputFolder(const std::string& dir, const std::string& option = "--out");

}  // namespace snakesim
