#include "common/file_io.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

#include "common/error.h"

namespace singulate {

void requireInputFile(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes) {
  const std::string name = path.string();
  if (name.empty()) throw InputError("<empty path>", "", "no " + what + " given (an empty path)");
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    throw InputError(name, "",
                     fmt::format("cannot open {}: {}", what, ec ? ec.message() : std::string("no such file")));
  }
  if (std::filesystem::is_directory(status)) throw InputError(name, "", fmt::format("{} is a directory", what));
  if (!std::filesystem::is_regular_file(status)) {
    throw InputError(name, "", fmt::format("{} is not a regular file", what));
  }
  const std::uintmax_t bytes = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(name, "", fmt::format("cannot read {}: {}", what, ec.message()));
  if (bytes > max_bytes) {
    throw InputError(name, "",
                     fmt::format("{} is {} bytes, more than the {} this reader accepts", what, bytes, max_bytes));
  }
}

std::string readInputFile(const std::filesystem::path& path, const std::string& what, std::uintmax_t max_bytes) {
  requireInputFile(path, what, max_bytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", fmt::format("cannot open {} for reading", what));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path.string(), "", fmt::format("error while reading {}", what));
  return text;
}

std::string readFileOrEmpty(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

void writeOutputFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw InputError(path.string(), "", "cannot write the file");
}

}  // namespace singulate
