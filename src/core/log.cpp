#include "ara/core/log.hpp"

#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "ara/core/error.hpp"

namespace ara::core {

void init_logging(std::string_view level) {
  const auto parsed = spdlog::level::from_str(std::string(level));
  if (parsed == spdlog::level::off && level != "off")
    throw InputError(fmt::format("unknown log level '{}' (use trace, debug, info, warn, error, off)", level));
  auto logger = spdlog::stderr_color_mt("ara");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

}  // namespace ara::core
