// keeler/parallel/thread_pool.hpp — the thread helpers: run a function on
// n threads (the calling thread is one of them), or n pieces of work on a
// few threads that take the next piece as they finish one, and forward the
// first exception any of them threw.
//
// The threads other than the caller's come from one pool per process,
// started on first use and kept: starting a thread for each pass costs
// more than a short pass, and a new thread may start late, after the
// caller has done its own piece and taken the others too. A worker that has just run a piece spins for pool_spin_time
// before it sleeps, as OpenMP runtimes do by default, so that a pass after
// a short serial part (the planets of the map's next segment) finds it
// awake; it does not spin when the process may use fewer cores than the
// pass has threads (an MPI rank bound to one core, say), where spinning
// would take the core from the thread with the work.
#pragma once

#include <keeler/core/config.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sched.h>
#endif
#if defined(__unix__)
#include <unistd.h>
#endif

KEELER_NAMESPACE_BEGIN
namespace detail {

/// How long an idle worker of the pool (or a caller waiting for the
/// workers) spins before it sleeps.
inline constexpr std::chrono::microseconds pool_spin_time{1000};

inline void cpu_relax() noexcept {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

/// The cores the calling thread may run on.
inline std::size_t allowed_cpus() noexcept {
#if defined(__linux__)
  cpu_set_t set;
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::size_t(CPU_COUNT(&set));
#endif
  return std::max<std::size_t>(1, std::thread::hardware_concurrency());
}

/// The process's id (0 where there is no getpid).
inline long process_id() noexcept {
#if defined(__unix__)
  return long(::getpid());
#else
  return 0;
#endif
}

/// Spins until ready() or for pool_spin_time (not at all unless spin);
/// returns ready()'s last value.
template <class Ready>
bool spin_until(bool spin, Ready ready) {
  if (!spin) return ready();
  const auto start = std::chrono::steady_clock::now();
  for (unsigned i = 1;; ++i) {
    if (ready()) return true;
    cpu_relax();
    if (i % 256 == 0 && std::chrono::steady_clock::now() - start > pool_spin_time) return ready();
  }
}

/// The process's worker threads. try_run hands out one pass at a time;
/// a caller that finds the pool in use (another thread's pass, or a pass
/// started from inside a pass) is told so and starts threads of its own,
/// and so does a process forked from the one that started the pool (its
/// workers did not come along).
class thread_pool {
 public:
  static thread_pool& shared() {
    static thread_pool pool;
    return pool;
  }

  thread_pool() = default;
  thread_pool(const thread_pool&) = delete;
  thread_pool& operator=(const thread_pool&) = delete;
  ~thread_pool() {
    if (process_id() != pid_) {  // a forked child: the workers are the parent's
      (void)w_.release();        // left alone, not joined or destroyed (the process is ending)
      return;
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
      gen_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

  /// Runs work(0) on the caller's thread and work(1) .. work(n-1) (n >= 2)
  /// on the pool's workers, and returns when all have returned; work must
  /// not throw. Returns false, having run nothing, if the pool is in use.
  template <class Work>
  bool try_run(std::size_t n, Work& work) {
    if (process_id() != pid_ || busy_.test_and_set(std::memory_order_acquire)) return false;
    struct release {
      std::atomic_flag& f;
      ~release() { f.clear(std::memory_order_release); }
    } done_with_pool{busy_};
    {
      std::lock_guard<std::mutex> lock(m_);
      while (workers_.size() < n - 1) {
        const std::uint64_t seen = gen_.load(std::memory_order_relaxed);
        workers_.emplace_back([this, seen] { serve(seen); });
      }
      spin_.store(allowed_cpus() >= n, std::memory_order_relaxed);
      fn_ = [](void* w, std::size_t k) { (*static_cast<Work*>(w))(k); };
      ctx_ = &work;
      next_ = 1, n_ = n;
      pending_.store(n - 1, std::memory_order_relaxed);
      gen_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    work(0);
    if (!spin_until(spin_.load(std::memory_order_relaxed),
                    [this] { return pending_.load(std::memory_order_acquire) == 0; })) {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [this] { return pending_.load(std::memory_order_acquire) == 0; });
    }
    return true;
  }

 private:
  void serve(std::uint64_t seen) {
    bool hot = true;  // ran a piece of the last pass: spin for the next
    for (;;) {
      if (!spin_until(hot && spin_.load(std::memory_order_relaxed),
                      [&] { return gen_.load(std::memory_order_acquire) != seen; })) {
        std::unique_lock<std::mutex> lock(m_);
        wake_.wait(lock, [&] { return gen_.load(std::memory_order_relaxed) != seen; });
      }
      std::unique_lock<std::mutex> lock(m_);
      if (stop_) return;
      seen = gen_.load(std::memory_order_relaxed);
      hot = next_ < n_;
      while (next_ < n_) {  // the pass's pieces not yet taken (under the lock: one taker each)
        const std::size_t k = next_++;
        void (*fn)(void*, std::size_t) = fn_;
        void* ctx = ctx_;
        lock.unlock();
        fn(ctx, k);
        if (pending_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
          std::lock_guard<std::mutex> g(m_);  // the caller checks pending_ under it: no lost wake-up
          done_.notify_one();
        }
        lock.lock();
      }
    }
  }

  // The workers and what they wait on, on the heap: a forked child leaves
  // them alone (a condition variable that had waiters in the parent cannot
  // be destroyed in the child: its destructor waits for them forever).
  struct waiting {
    std::mutex m;
    std::condition_variable wake, done;
    std::vector<std::thread> workers;
  };
  std::atomic_flag busy_ = ATOMIC_FLAG_INIT;
  std::unique_ptr<waiting> w_ = std::make_unique<waiting>();
  std::mutex& m_ = w_->m;
  std::condition_variable &wake_ = w_->wake, &done_ = w_->done;
  std::vector<std::thread>& workers_ = w_->workers;
  const long pid_ = process_id();
  std::atomic<std::uint64_t> gen_{0};  // a new pass (or the stop) bumps it
  std::atomic<std::size_t> pending_{0};
  std::atomic<bool> spin_{false};  // the pass's threads have a core each
  void (*fn_)(void*, std::size_t) = nullptr;
  void* ctx_ = nullptr;
  std::size_t next_ = 0, n_ = 0;
  bool stop_ = false;
};

/// Calls work(k) for k = 0 .. n-1, k = 0 on the caller's thread and the
/// others on the pool's workers (or, when the pool is in use, on threads
/// started for this call); waits for all, then rethrows the exception of
/// the lowest k that threw, if any. The calls may run at the same time and
/// must not depend on which thread runs them.
template <class Work>
void run_parallel(std::size_t n, Work&& work) {
  if (n <= 1) {
    if (n == 1) work(std::size_t(0));
    return;
  }
  std::vector<std::exception_ptr> errors(n);
  auto guarded = [&](std::size_t k) noexcept {
    try {
      work(k);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  if (!thread_pool::shared().try_run(n, guarded)) {
    std::vector<std::thread> own;
    own.reserve(n - 1);
    for (std::size_t k = 1; k < n; ++k) own.emplace_back(guarded, k);
    guarded(0);
    for (auto& t : own) t.join();
  }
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
