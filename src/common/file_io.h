#pragma once
// Whole-file reads of user input. A path that is missing, a directory, a device, too long,
// a symlink loop, unreadable or larger than the limit is an InputError naming the path
// and what is wrong with it, never an internal error.

#include <cstdint>
#include <filesystem>
#include <string>

namespace singulate {

/// Inputs above this many bytes are refused unless a reader allows more: the largest
/// shipped text input (a URDF, a model, a results file) is well under a megabyte.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{256} << 20;

/// Throws InputError(path, "", what_is_wrong) unless `path` names a readable regular
/// file (after following symlinks) of at most `max_bytes`. `what` names the kind of file
/// in the message ("URDF file", "likelihood model file").
void requireInputFile(const std::filesystem::path& path, const std::string& what,
                      std::uintmax_t max_bytes = kMaxInputFileBytes);

/// The bytes of the file at `path`, after requireInputFile.
std::string readInputFile(const std::filesystem::path& path, const std::string& what,
                          std::uintmax_t max_bytes = kMaxInputFileBytes);

/// The bytes of a file the program itself writes or the system provides (a log, a summary
/// another process may not have finished, /proc): "" when it is missing or unreadable.
std::string readFileOrEmpty(const std::filesystem::path& path);

/// Writes `text` to `path` (created or truncated). Throws InputError(path, "", ...) when
/// it cannot.
void writeOutputFile(const std::filesystem::path& path, const std::string& text);

}  // namespace singulate
