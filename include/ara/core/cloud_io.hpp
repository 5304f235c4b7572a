#pragma once
// PCD files through PCL's io (the PCL headers stay inside the .cpp).
#include <string>

#include "ara/core/cloud.hpp"

namespace ara::core {

enum class PcdFormat { ascii, binary, binary_compressed };

/// Writes x, y, z fields; keeps width and height (organised clouds stay organised). Throws InputError
/// when the file cannot be written.
void write_pcd(const std::string& path, const Cloud& cloud, PcdFormat format = PcdFormat::binary);
/// Reads any PCD with float x, y, z fields (other fields ignored). A missing file, a truncated or
/// malformed one, or one without x/y/z throws InputError naming the file and the problem.
Cloud read_pcd(const std::string& path);

}  // namespace ara::core
