// keeler/core/detail/parallel.hpp — the thread helpers: run a function on
// n threads (the calling thread is one of them), or n pieces of work on a
// few threads that take the next piece as they finish one, and forward the
// first exception any of them threw.
#pragma once

#include <keeler/core/config.hpp>

#include <algorithm>
#include <atomic>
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

/// Calls work(k) for k = 0 .. n-1 on min(threads, n) threads (the caller's
/// is one): each thread takes the lowest k not yet taken when it finishes
/// its last, so a slower core or a slower piece of work holds up no thread.
/// Which thread runs which k varies; work(k) must not depend on it. Waits
/// for all, then rethrows the exception of the lowest k that threw, if any
/// (the pieces after a throw still run).
template <class Work>
void run_dynamic(std::size_t threads, std::size_t n, Work&& work) {
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  const std::size_t nth = std::max<std::size_t>(1, std::min(threads, n));
  run_parallel(nth, [&](std::size_t) {
    for (std::size_t k = next++; k < n; k = next++) {
      try {
        work(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  });
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace detail
KEELER_NAMESPACE_END
