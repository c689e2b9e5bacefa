// examples/fomalhaut/text.hpp — how the example writes numbers and times
// into its report and progress lines.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace fomalhaut {

/// v formatted by the printf format f ("%.4g" by default).
inline std::string fmt(double v, const char* f = "%.4g") {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

/// Wall time since t0, in seconds.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace fomalhaut
