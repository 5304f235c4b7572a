#pragma once
// Logging goes to stderr through spdlog, so that stdout stays free for --json output.
#include <string_view>

namespace ara::core {

/// Sets the default spdlog logger to a stderr sink at `level` ("trace" ... "off"); throws InputError
/// for an unknown level name.
void init_logging(std::string_view level);

}  // namespace ara::core
