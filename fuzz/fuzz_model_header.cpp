// The segmentation model file's header (format, widths, kernel, skips), without libtorch: the input
// is the four fields in that order, each one byte n (0xff: the field is absent) and n little-endian
// int64 values; where the input ends, the remaining fields are absent.
#include <cstring>

#include "ara/inspection/segnet.hpp"
#include "fuzz_input.hpp"

namespace {
std::optional<std::vector<std::int64_t>> field(const std::uint8_t*& data, const std::uint8_t* end) {
  if (data == end || *data == 0xff) {
    if (data != end) ++data;
    return std::nullopt;
  }
  std::vector<std::int64_t> values(*data++);
  for (auto& v : values) {
    std::uint8_t bytes[8] = {};
    for (auto& b : bytes) b = data == end ? 0 : *data++;
    std::memcpy(&v, bytes, 8);  // little-endian host (x86-64)
  }
  return values;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::uint8_t* end = data + size;
  ara::inspection::ModelHeader header;
  header.format = field(data, end);
  header.widths = field(data, end);
  header.kernel = field(data, end);
  header.skips = field(data, end);
  ara::fuzz::parse_or_reject([&] {
    const ara::inspection::SegNetConfig config = ara::inspection::config_from_header(header, "fuzz.pt");
    // An accepted header describes exactly the network it stores: nothing truncated or reinterpreted.
    ara::fuzz::require(ara::inspection::header_of(config) == header, "an accepted header round-trips");
  });
  return 0;
}
