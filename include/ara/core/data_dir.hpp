#pragma once
// Where the program finds its shipped data (models/, config/, worlds/): from its own location, not
// from the working directory, so that `ara` works from anywhere.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace ara::core {

/// The environment variable that overrides the data directory (searched alone when set).
inline constexpr const char* kDataDirVariable = "ARA_DATA_DIR";

/// The data directories of this process, in search order: $ARA_DATA_DIR alone when it is set and not
/// empty; otherwise `<dir of the running executable>/../share/ara`, which is the installed layout
/// (`<prefix>/bin/ara`, `<prefix>/share/ara`) and the build tree's (`build/share/ara` links to the
/// source tree's data directories).
std::vector<std::filesystem::path> data_dirs();

/// `dir / file` for the first of `dirs` that holds `file` (a relative path such as "models/ara.urdf").
/// Throws InputError naming `file` and every path looked at when none does.
std::string find_data_file(std::string_view file, const std::vector<std::filesystem::path>& dirs);

/// The shipped data file `file` (e.g. "models/ara.urdf") of this program: find_data_file in data_dirs().
std::string data_path(std::string_view file);

}  // namespace ara::core
