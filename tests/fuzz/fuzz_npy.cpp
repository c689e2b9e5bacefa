// libFuzzer driver for the .npy reader (keeler::read_npy_bytes): any input
// must be read or refused with keeler::file_error. Another exception, a
// crash, undefined behaviour (UBSan) or an allocation beyond the
// -malloc_limit_mb the CI run sets is a bug.
#include <keeler/io/npy.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const auto a = keeler::read_npy_bytes<double>(bytes, "fuzz.npy");
    std::size_t n = 1;
    for (const auto d : a.shape) n *= d;
    if (n != a.data.size()) std::abort();  // a valid reading holds what its shape says
  } catch (const keeler::file_error&) {
  }
  try {
    (void)keeler::read_npy_bytes<std::int64_t>(bytes, "fuzz.npy");
  } catch (const keeler::file_error&) {
  }
  return 0;
}
