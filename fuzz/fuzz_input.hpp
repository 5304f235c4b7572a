#pragma once
// What every fuzz target shares. A parser may reject bad input only with InputError (ParameterError
// included); any other exception escapes LLVMFuzzerTestOneInput, aborts, and libFuzzer keeps the
// input as a crash. So do sanitizer reports, leaks, inputs slower than -timeout and failed properties.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ara/core/error.hpp"

namespace ara::fuzz {

inline std::string text_of(const std::uint8_t* data, std::size_t size) { return {reinterpret_cast<const char*>(data), size}; }

/// Runs `parse`; rejecting the input with InputError is the parser doing its job.
template <class Parse>
void parse_or_reject(Parse&& parse) {
  try {
    parse();
  } catch (const core::InputError&) {
  }
}

/// A property every accepted input must have; aborts (a finding) when it does not.
inline void require(bool holds, const char* property) {
  if (holds) return;
  std::fprintf(stderr, "fuzz property failed: %s\n", property);
  std::abort();
}

}  // namespace ara::fuzz
