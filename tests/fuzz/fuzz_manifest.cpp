// libFuzzer driver for the checkpoint manifest parser and the checksum:
// any input must be parsed or refused with keeler::file_error.
#include <keeler/io/checkpoint.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)keeler::detail::crc32(data, size);
  try {
    const auto entries =
        keeler::detail::parse_manifest(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz");
    for (const auto& e : entries)
      if (!keeler::detail::checkpoint_name_ok(e.name)) std::abort();
  } catch (const keeler::file_error&) {
  }
  return 0;
}
