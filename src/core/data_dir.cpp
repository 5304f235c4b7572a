#include "ara/core/data_dir.hpp"

#include <cstdlib>

#include <fmt/format.h>

#include "ara/core/error.hpp"

namespace ara::core {

std::vector<std::filesystem::path> data_dirs() {
  const char* env = std::getenv(kDataDirVariable);
  if (env != nullptr && *env != '\0') return {env};
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw InputError(fmt::format("cannot find the program's data: /proc/self/exe: {} (set {})", ec.message(), kDataDirVariable));
  return {(exe.parent_path().parent_path() / "share" / "ara").lexically_normal()};
}

std::string find_data_file(std::string_view file, const std::vector<std::filesystem::path>& dirs) {
  std::string looked;
  for (const auto& dir : dirs) {
    const std::filesystem::path p = dir / file;
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p.string();
    looked += (looked.empty() ? "" : ", ") + p.string();
  }
  throw InputError(fmt::format("{}: no such data file; looked at {} (set {} to the directory that holds models/, config/ and worlds/)",
                               file, looked.empty() ? "nothing" : looked, kDataDirVariable));
}

std::string data_path(std::string_view file) { return find_data_file(file, data_dirs()); }

}  // namespace ara::core
