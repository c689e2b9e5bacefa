// The thread helpers (parallel/thread_pool.hpp): every piece of work runs
// exactly once, on the threads the contract names, the lowest piece's
// exception comes back, and a pass started while the pool is in use (from
// inside a pass, or from several threads at once) still completes.
#include <keeler/parallel/thread_pool.hpp>

#include <catch2/catch.hpp>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#if defined(__unix__)
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#endif

namespace kd = keeler::detail;

TEST_CASE("run_parallel runs each k once: k = 0 on the caller's thread, the others on other threads", "[parallel]") {
  const auto caller = std::this_thread::get_id();
  for (int round = 0; round < 200; ++round) {
    const std::size_t n = 2 + std::size_t(round % 7);
    std::vector<std::atomic<int>> runs(n);
    std::vector<std::thread::id> who(n);
    kd::run_parallel(n, [&](std::size_t k) {
      runs[k].fetch_add(1);
      who[k] = std::this_thread::get_id();
    });
    for (std::size_t k = 0; k < n; ++k) {
      INFO("round " << round << ", n = " << n << ", k = " << k);
      REQUIRE(runs[k].load() == 1);
      if (k == 0)
        REQUIRE(who[k] == caller);
      else
        REQUIRE(who[k] != caller);
    }
  }
}

TEST_CASE("run_parallel's pieces run at the same time", "[parallel]") {
  // Each of n pieces waits until all n have started: passes only if they
  // run concurrently (a pool that ran them one after another would hang,
  // and ctest's timeout would fail the test).
  for (const std::size_t n : {2, 3, 5}) {
    std::atomic<std::size_t> started{0};
    kd::run_parallel(n, [&](std::size_t) {
      started.fetch_add(1);
      while (started.load() < n) std::this_thread::yield();
    });
    REQUIRE(started.load() == n);
  }
}

TEST_CASE("run_parallel rethrows the lowest piece's exception after all pieces ran", "[parallel]") {
  std::vector<std::atomic<int>> runs(6);
  try {
    kd::run_parallel(6, [&](std::size_t k) {
      runs[k].fetch_add(1);
      if (k == 2 || k == 4) throw std::runtime_error("piece " + std::to_string(k));
    });
    FAIL("no exception");
  } catch (const std::runtime_error& e) {
    REQUIRE(std::string(e.what()) == "piece 2");
  }
  for (auto& r : runs) REQUIRE(r.load() == 1);
  // The pool serves the next pass after a throw.
  std::atomic<int> after{0};
  kd::run_parallel(3, [&](std::size_t) { after.fetch_add(1); });
  REQUIRE(after.load() == 3);
}

TEST_CASE("a pass started inside a pass, and passes from several threads at once, complete", "[parallel]") {
  std::atomic<int> inner{0};
  kd::run_parallel(2, [&](std::size_t) { kd::run_parallel(3, [&](std::size_t) { inner.fetch_add(1); }); });
  REQUIRE(inner.load() == 6);

  std::vector<std::size_t> sums(4, 0);
  std::vector<std::thread> callers;
  for (std::size_t c = 0; c < sums.size(); ++c)
    callers.emplace_back([&, c] {
      for (int round = 0; round < 50; ++round) {
        std::atomic<std::size_t> part{0};
        kd::run_dynamic(3, 40, [&](std::size_t k) { part.fetch_add(k); });
        sums[c] += part.load();
      }
    });
  for (auto& t : callers) t.join();
  for (const std::size_t s : sums) REQUIRE(s == 50 * (40 * 39 / 2));
}

TEST_CASE("a process forked after the pool started runs its passes on threads of its own", "[parallel]") {
#if defined(__unix__)
  std::atomic<int> warm{0};
  kd::run_parallel(2, [&](std::size_t) { warm.fetch_add(1); });  // the pool has a worker now
  REQUIRE(warm.load() == 2);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    // The parent's workers are not in this process: a pass handed to them
    // would wait forever, and so would joining them at exit. SIGALRM ends
    // a child that hangs, and the parent sees it killed.
    alarm(60);
    std::atomic<int> runs{0};
    kd::run_parallel(3, [&](std::size_t) { runs.fetch_add(1); });
    std::exit(runs.load() == 3 ? 0 : 1);  // exit, not _exit: the pool's destructor runs too
  }
  int status = 0;
  REQUIRE(waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  REQUIRE(WEXITSTATUS(status) == 0);
#endif
}
