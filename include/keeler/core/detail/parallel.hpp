// keeler/core/detail/parallel.hpp — the one thread helper: run a function on
// n threads (the calling thread is one of them) and forward the first
// exception any of them threw.
#pragma once

#include <keeler/core/config.hpp>

#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

KEELER_NAMESPACE_BEGIN
namespace detail {

/// Calls work(k) for k = 0 .. n-1, each on its own thread (k = 0 on the
/// caller's); waits for all, then rethrows the exception of the lowest k
/// that threw, if any.
template <class Work>
void run_parallel(std::size_t n, Work&& work) {
  if (n <= 1) {
    if (n == 1) work(std::size_t(0));
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  std::vector<std::thread> pool;
  pool.reserve(n - 1);
  for (std::size_t k = 1; k < n; ++k)
    pool.emplace_back([&, k] {
      try {
        work(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    });
  try {
    work(std::size_t(0));
  } catch (...) {
    errors[0] = std::current_exception();
  }
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace detail
KEELER_NAMESPACE_END
