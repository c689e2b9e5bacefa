// What one vectorized operation costs on the machine at hand, in the form
// keeler's lane kernels use them: independent lanes over arrays that stay in
// the L1 cache, compiled with the build's flags. docs/wisdom_holman.md
// ("Operations per particle-step") multiplies these by the count of each
// operation in a Wisdom-Holman step to get the floor that divisions and
// square roots alone put under the step.
//
// BM_operation_divide:  a[i] = b[i] / c[i]
// BM_operation_sqrt:    a[i] = sqrt(b[i])
// BM_operation_fma8:    a[i] = eight chained multiply-adds of b[i], c[i]
// Counter ns_per_element: wall time per element (per lane).
#include "bench_util.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <vector>

namespace {
constexpr std::size_t lanes = 2048;  // 3 x 16 KB: L1-resident

struct arrays {
  std::vector<double> a = std::vector<double>(lanes), b = std::vector<double>(lanes), c = std::vector<double>(lanes);
  arrays() {
    for (std::size_t i = 0; i < lanes; ++i) b[i] = 1.5 + 1e-3 * double(i), c[i] = 0.7 + 1e-4 * double(i);
  }
};

template <class Op>
void run(benchmark::State& st, Op op) {
  arrays x;
  double* __restrict a = x.a.data();
  const double* __restrict b = x.b.data();
  const double* __restrict c = x.c.data();
  const double ns = keeler_bench::timed_loop(st, [&] {
    for (std::size_t i = 0; i < lanes; ++i) a[i] = op(b[i], c[i]);  // vectorizes
    benchmark::ClobberMemory();
  });
  st.counters["ns_per_element"] = ns / (double(lanes) * double(st.iterations()));
}

void BM_operation_divide(benchmark::State& st) {
  run(st, [](double b, double c) { return b / c; });
}
void BM_operation_sqrt(benchmark::State& st) {
  run(st, [](double b, double) { return std::sqrt(b); });
}
void BM_operation_fma8(benchmark::State& st) {
  run(st, [](double b, double c) {
    double s = b;
    for (int k = 0; k < 8; ++k) s = s * c + b;
    return s;
  });
}
BENCHMARK(BM_operation_divide);
BENCHMARK(BM_operation_sqrt);
BENCHMARK(BM_operation_fma8);
}  // namespace
