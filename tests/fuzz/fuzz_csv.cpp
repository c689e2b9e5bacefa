// libFuzzer driver for the CSV reader (keeler::read_csv_text): any input
// must be read or refused with keeler::file_error.
#include <keeler/io/csv.hpp>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto t = keeler::read_csv_text(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
    if (t.columns.size() != t.names.size()) std::abort();
    for (const auto& c : t.columns)
      if (c.size() != t.rows()) std::abort();  // a valid table is rectangular
  } catch (const keeler::file_error&) {
  }
  return 0;
}
