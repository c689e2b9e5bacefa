// keeler/parallel/mpi.hpp — runs that outgrow one machine: one ensemble's
// test particles split over MPI ranks, and surveys of many models shared
// out to ranks as they come free. Optional: only programs that include this
// header need MPI (CMake: KEELER_WITH_MPI, target keeler::mpi); the rest of
// keeler is MPI-free. docs/parallel.md has the whole picture.
//
// One ensemble (integrate_distributed, run_distributed). Every rank holds
// the same starting batch and the same integrator; rank r of p takes the
// contiguous share [n r / p, n (r + 1) / p) of the particles (share_of) and
// integrates only those, with the integrator's own threads; the planets are
// computed on every rank (they are few, and this way no rank waits for
// another during a chunk). Test particles do not act on each other and
// keeler's integrators give each particle the same bits however a batch is
// split (tests/integrate: thread counts and splits), so the gathered
// survivors (in the start's order), removal records (by time, then id, as
// one process sorts them) and anything binned from them on rank 0 are
// bitwise those of one process, for any number of ranks and threads.
//
// Checkpoints (run_distributed). After each chunk every rank writes its
// share — particles, and the removals it holds — as a checkpoint of its own
// (io/checkpoint.hpp) in plan.dir/c<k>/r<rank>; when every rank has written
// (an MPI_Allreduce agrees on success), rank 0 commits by writing the run's
// record in plan.dir (fingerprint, chunk k, the number of ranks, each
// share's particle count, the planets), and only then removes the chunk
// before. A job killed at any moment leaves a committed chunk whose shares
// are all on the disk; a restart — with the same or another number of ranks
// — reads the record, each rank reads the old shares that overlap its new
// share, and the run goes on bitwise as if never stopped. plan.dir must be
// on a file system every rank sees (a cluster's shared scratch).
//
// Surveys (survey). Models 0 .. n-1 are handed out by a counter on rank 0
// that every rank increments atomically (MPI-3 one-sided MPI_Fetch_and_op):
// a rank that finishes a model takes the next one. A model that throws is
// reported as failed, and the others go on. The results come back to rank 0
// in model order.
//
// Errors: a failure on one rank (a file that cannot be written, bad input)
// is agreed on by all ranks before anyone goes on, and every rank throws
// the failing rank's message (the lowest such rank), with its type
// (keeler::invalid_input, keeler::file_error, otherwise keeler::error), so
// no rank is left waiting in a collective call.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/integrate/ensemble.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/io/checkpoint.hpp>

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace mpi {

/// MPI for the life of a program: MPI_Init_thread (threads may run inside
/// a rank; only the calling thread makes MPI calls) and MPI_Finalize. If
/// MPI is already initialised, nothing is done either way.
class session {
 public:
  session(int& argc, char**& argv) {
    int ready = 0;
    MPI_Initialized(&ready);
    if (!ready) {
      int provided = 0;
      MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
      owner_ = true;
    }
  }
  session(const session&) = delete;
  session& operator=(const session&) = delete;
  ~session() {
    if (owner_) MPI_Finalize();
  }

 private:
  bool owner_ = false;
};

inline int rank(MPI_Comm comm = MPI_COMM_WORLD) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}
inline int size(MPI_Comm comm = MPI_COMM_WORLD) {
  int p = 1;
  MPI_Comm_size(comm, &p);
  return p;
}

/// Particles [begin, end) of a batch.
struct range {
  std::size_t begin = 0, end = 0;
  std::size_t size() const { return end - begin; }
};

/// Rank r's share of n particles over p ranks: [n r / p, n (r + 1) / p);
/// the shares differ in size by at most one and cover 0 .. n in rank order.
inline range share_of(std::size_t n, int r, int p) {
  detail::require(p >= 1, "keeler::mpi::share_of", "ranks", p, "must be >= 1");
  detail::require(r >= 0 && r < p, "keeler::mpi::share_of", "rank", r, "must be in [0, ranks)");
  // floor(n k / p) without overflow: (n mod p) k < p^2 < 2^62.
  const auto at = [&](int k) {
    const auto q = std::size_t(p), kk = std::size_t(k);
    return n / q * kk + n % q * kk / q;
  };
  return {at(r), at(r + 1)};
}

/// Particles [r.begin, r.end) of b, in order.
template <class T>
particle_batch<T> slice(const particle_batch<T>& b, range r) {
  particle_batch<T> out;
  out.reserve(r.size());
  for (std::size_t i = r.begin; i < r.end; ++i) out.push_back(b, i);
  return out;
}

namespace detail {

using keeler::detail::require;

enum class failure : int { none = 0, invalid_input = 1, file_error = 2, other = 3 };

/// MPI counts are ints: a message of more doubles is refused with the rule.
inline int count_of(std::size_t n, const char* what) {
  require(n <= std::size_t(INT_MAX), "keeler::mpi", what, double(n),
          "must be < 2^31 doubles per rank per message (split the run over more ranks)");
  return int(n);
}

/// Each rank's doubles, concatenated in rank order, on root (everywhere:
/// on every rank); the other ranks get nothing.
inline std::vector<double> gather_doubles(const std::vector<double>& mine, MPI_Comm comm, int root, bool everywhere) {
  const int p = size(comm);
  const int n = count_of(mine.size(), "message");
  const auto ranks = std::size_t(p);
  std::vector<int> counts(ranks), offsets(ranks);
  if (everywhere)
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  else
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm);
  std::size_t total = 0;
  for (int q = 0; q < p; ++q)
    offsets[std::size_t(q)] = count_of(total, "gathered message"), total += std::size_t(counts[std::size_t(q)]);
  std::vector<double> all;
  if (everywhere || rank(comm) == root) all.resize(total);
  if (everywhere) {
    count_of(total, "gathered message");
    MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, comm);
  } else {
    if (rank(comm) == root) count_of(total, "gathered message");
    MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE, root, comm);
  }
  return all;
}

inline npy_array<double> rows_of(std::vector<double> data, std::size_t columns) {
  npy_array<double> a;
  a.shape = {data.size() / columns, columns};
  a.data = std::move(data);
  return a;
}

}  // namespace detail

/// Runs f on every rank of comm; if it throws on any rank, every rank throws
/// the message of the lowest failing rank with its type (see the header).
/// Use it around work that may fail on some ranks only (files, input), so
/// that no rank is left waiting in the next collective call.
template <class F>
void collectively(MPI_Comm comm, F&& f) {
  using detail::failure;
  failure mine = failure::none;
  std::string what;
  std::exception_ptr err;
  try {
    f();
  } catch (const invalid_input& e) {
    mine = failure::invalid_input, what = e.what(), err = std::current_exception();
  } catch (const file_error& e) {
    mine = failure::file_error, what = e.what(), err = std::current_exception();
  } catch (const std::exception& e) {
    mine = failure::other, what = e.what(), err = std::current_exception();
  }
  const int me = rank(comm), key = mine == failure::none ? INT_MAX : me;
  int first = INT_MAX;
  MPI_Allreduce(&key, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == INT_MAX) return;
  int kind = int(mine), len = int(what.size());
  MPI_Bcast(&kind, 1, MPI_INT, first, comm);
  MPI_Bcast(&len, 1, MPI_INT, first, comm);
  what.resize(std::size_t(len));
  MPI_Bcast(what.data(), len, MPI_CHAR, first, comm);
  if (me == first) std::rethrow_exception(err);
  const std::string msg = "rank " + std::to_string(first) + ": " + what;
  if (failure(kind) == failure::invalid_input) throw invalid_input(msg);
  if (failure(kind) == failure::file_error) throw file_error(msg);
  throw error(msg);
}

/// The ranks' batches concatenated in rank order, on root (and on every
/// rank if everywhere); the other ranks get an empty batch.
inline particle_batch<double> gather(const particle_batch<double>& mine, MPI_Comm comm = MPI_COMM_WORLD, int root = 0,
                                     bool everywhere = false) {
  auto all = detail::gather_doubles(batch_rows(mine).data, comm, root, everywhere);
  if (!everywhere && rank(comm) != root) return {};
  return batch_from_rows<double>(detail::rows_of(std::move(all), 8));
}

/// The ranks' removal records, sorted by time (in the direction dir of the
/// run) then id — the order one process gives — on root (and everywhere if
/// asked).
inline std::vector<removal_record<double>> gather(const std::vector<removal_record<double>>& mine, double dir,
                                                  MPI_Comm comm = MPI_COMM_WORLD, int root = 0,
                                                  bool everywhere = false) {
  auto all = detail::gather_doubles(keeler::detail::removal_rows(mine).data, comm, root, everywhere);
  if (!everywhere && rank(comm) != root) return {};
  auto out = keeler::detail::removals_from_rows(detail::rows_of(std::move(all), 11));
  keeler::detail::sort_removals(out, dir);
  return out;
}

/// root's batch on every rank.
inline particle_batch<double> broadcast(const particle_batch<double>& b, MPI_Comm comm = MPI_COMM_WORLD, int root = 0) {
  std::vector<double> rows;
  if (rank(comm) == root) rows = batch_rows(b).data;
  long long n = (long long)rows.size();
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, comm);
  rows.resize(std::size_t(n));
  MPI_Bcast(rows.data(), detail::count_of(rows.size(), "message"), MPI_DOUBLE, root, comm);
  return batch_from_rows<double>(detail::rows_of(std::move(rows), 8));
}

/// Where the gathered results go.
enum class results { root, everywhere };

/// An ensemble integrated over the ranks, its results on rank 0 (or on
/// every rank): particles in the start's order, this call's removals.
struct distributed_result {
  particle_batch<double> particles;
  std::vector<removal_record<double>> removals;
};

namespace detail {

/// Integrates `mine` from a to b; observations are gathered to rank 0 and
/// handed to obs there, in time order, after the span.
template <class I, class Observer>
void integrate_share(I& integ, particle_batch<double>& mine, double a, double b, bool first, Observer& obs,
                     MPI_Comm comm) {
  if constexpr (std::is_same_v<std::remove_cvref_t<Observer>, no_observer>) {
    (void)first, (void)obs;
    collectively(comm, [&] { integ.integrate(mine, a, b); });
  } else {
    std::vector<std::pair<double, particle_batch<double>>> seen;
    collectively(comm, [&] {
      integ.integrate(mine, a, b,
                      keeler::detail::chunk_share(obs, a, b, first, [&](double t, const particle_batch<double>& p) {
                        seen.emplace_back(t, p);
                      }));
    });
    // Every rank saw the same times (the observer is the same on each).
    for (auto& [t, part] : seen) {
      const auto whole = gather(part, comm);
      if (rank(comm) == 0) obs(t, whole);
    }
  }
}

}  // namespace detail

/// Integrates `all` (the same batch on every rank) from t0 to t1 over the
/// ranks of comm, each rank its share_of the particles (see the header).
/// The observer, if any, is called on rank 0 with the whole batch at each
/// of its times (after the span: the snapshots wait in memory until then).
template <integrator I, class Observer = no_observer>
  requires(std::is_same_v<typename I::scalar_type, double>)
distributed_result integrate_distributed(I& integ, const particle_batch<double>& all, double t0, double t1,
                                         MPI_Comm comm = MPI_COMM_WORLD, Observer&& obs = Observer{},
                                         results where = results::root) {
  particle_batch<double> mine = slice(all, share_of(all.size(), rank(comm), size(comm)));
  const std::size_t before = integ.removals().size();
  detail::integrate_share(integ, mine, t0, t1, true, obs, comm);
  const std::vector<removal_record<double>> fresh(integ.removals().begin() + std::ptrdiff_t(before),
                                                  integ.removals().end());
  const bool every = where == results::everywhere;
  distributed_result out;
  out.particles = gather(mine, comm, 0, every);
  out.removals = gather(fresh, t1 >= t0 ? 1.0 : -1.0, comm, 0, every);
  return out;
}

namespace detail {

inline std::filesystem::path share_dir(const std::filesystem::path& dir, std::uint64_t chunk, int r) {
  return dir / ("c" + std::to_string(chunk)) / ("r" + std::to_string(r));
}

/// Removes plan.dir/c<j> for every j other than keep (half-written or
/// superseded chunks); rank 0 only.
inline void remove_other_chunks(const std::filesystem::path& dir, std::uint64_t keep) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.size() > 1 && name[0] == 'c' && name.find_first_not_of("0123456789", 1) == std::string::npos &&
        name != "c" + std::to_string(keep))
      stale.push_back(e.path());
  }
  for (const auto& p : stale) fs::remove_all(p, ec);  // best effort: a stale chunk is never read
}

}  // namespace detail

/// Runs integ from t0 to t1 in checkpointed chunks over the ranks of comm
/// (see the header): the distributed run_checkpointed. `start` is the same
/// batch on every rank. The result (particles, all removals) is on rank 0,
/// or on every rank with results::everywhere; t, chunks_run and finished on
/// every rank. plan.on_chunk is called on rank 0 (its particle count is the
/// whole run's); the observer is called on rank 0 with the whole batch.
/// Every rank's integrator ends with the same planets.
template <integrator I, class Observer = no_observer>
  requires(std::is_same_v<typename I::scalar_type, double>)
checkpointed_run<double> run_distributed(I& integ, const particle_batch<double>& start, double t0, double t1,
                                         const checkpoint_plan<double>& plan, MPI_Comm comm = MPI_COMM_WORLD,
                                         Observer&& obs = Observer{}, results where = results::root) {
  constexpr bool carries_planets = I::carries_planets;
  constexpr const char* who = "keeler::mpi::run_distributed";
  const int me = rank(comm), p = size(comm);
  const keeler::detail::chunk_schedule sched(who, t0, t1, plan.chunk);
  const std::vector<double> fp = keeler::detail::run_fingerprint(integ, start.size(), t0, t1, plan);

  checkpointed_run<double> run;
  particle_batch<double> mine;
  std::vector<removal_record<double>> held;  // the removals this rank keeps in its checkpoints
  std::uint64_t done = 0;
  collectively(comm, [&] {
    std::optional<checkpoint> rec;
    if (me == 0) make_writable_directory(plan.dir, "run_distributed: checkpoint directory");
    rec = read_checkpoint(plan.dir);
    if (!rec) {
      mine = slice(start, share_of(start.size(), me, p));
      return;
    }
    if (!rec->arrays.count("counts"))
      throw invalid_input(std::string(who) + ": the checkpoint in '" + plan.dir.string() +
                          "' was written by one process (run_checkpointed): go on with run_checkpointed, or remove it");
    keeler::detail::require_same_run(rec->at("fingerprint").data, fp, plan.dir, who);
    done = std::uint64_t(rec->at("chunks").data.at(0));
    const auto& counts = rec->at("counts").data;  // particles per old share, in rank order
    std::size_t total = 0;
    for (double c : counts) total += std::size_t(c);
    const range want = share_of(total, me, p);
    std::size_t first = 0;
    for (std::size_t q = 0; q < counts.size(); ++q) {
      const range old{first, first + std::size_t(counts[q])};
      first = old.end;
      const bool overlaps = old.begin < want.end && want.begin < old.end;
      if (!overlaps && !(me == 0)) continue;
      const auto dir = detail::share_dir(plan.dir, done, int(q));
      const auto c = read_checkpoint(dir);
      if (!c) throw file_error(std::string(who) + ": the committed chunk's share '" + dir.string() + "' is missing");
      if (me == 0) {  // rank 0 takes over every old share's removals
        const auto r = keeler::detail::removals_from_rows(c->at("removals"));
        held.insert(held.end(), r.begin(), r.end());
      }
      if (!overlaps) continue;
      const auto b = batch_from_rows<double>(c->at("particles"));
      if (b.size() != old.size())
        throw file_error(std::string(who) + ": share '" + dir.string() + "' holds " + std::to_string(b.size()) +
                         " particles, the record says " + std::to_string(old.size()));
      for (std::size_t i = std::max(old.begin, want.begin); i < std::min(old.end, want.end); ++i)
        mine.push_back(b, i - old.begin);
    }
    if constexpr (carries_planets) keeler::detail::restore_planets(integ, rec->at("planets"), sched.end(done));
  });
  if (me == 0) keeler::detail::sort_removals(held, sched.dir);
  run.t = sched.end(done);
  const auto wall0 = std::chrono::steady_clock::now();
  while (done < sched.chunks && run.chunks_run < plan.max_chunks) {
    const double a = sched.end(done), b = sched.end(done + 1);
    const std::size_t before = integ.removals().size();
    detail::integrate_share(integ, mine, a, b, done == 0, obs, comm);
    held.insert(held.end(), integ.removals().begin() + std::ptrdiff_t(before), integ.removals().end());
    ++done, ++run.chunks_run;
    run.t = b;

    // Phase 1: every rank writes its share of chunk `done`.
    collectively(comm, [&] {
      checkpoint c;
      c.arrays["particles"] = batch_rows(mine);
      c.arrays["removals"] = keeler::detail::removal_rows(held);
      write_checkpoint(detail::share_dir(plan.dir, done, me), c);
    });
    // Phase 2: rank 0 commits the chunk, then the chunk before is removed.
    const auto n = (unsigned long long)mine.size();
    std::vector<unsigned long long> counts{};
    counts.resize(std::size_t(p));
    MPI_Gather(&n, 1, MPI_UNSIGNED_LONG_LONG, counts.data(), 1, MPI_UNSIGNED_LONG_LONG, 0, comm);
    std::size_t total = 0;
    collectively(comm, [&] {
      if (me != 0) return;
      checkpoint rec;
      rec.arrays["fingerprint"] = {{fp.size()}, fp};
      rec.arrays["chunks"] = {{1}, {double(done)}};
      rec.arrays["counts"] = {{counts.size()}, std::vector<double>(counts.begin(), counts.end())};
      if constexpr (carries_planets) rec.arrays["planets"] = keeler::detail::planet_rows(integ.system());
      write_checkpoint(plan.dir, rec);
      detail::remove_other_chunks(plan.dir, done);
      for (auto c : counts) total += std::size_t(c);
    });
    if (me == 0 && plan.on_chunk) plan.on_chunk(keeler::detail::make_report(sched, done, run.chunks_run, total, wall0));
  }
  run.finished = done >= sched.chunks;
  const bool every = where == results::everywhere;
  run.particles = gather(mine, comm, 0, every);
  run.removals = gather(held, sched.dir, comm, 0, every);
  return run;
}

/// One model of a survey, as rank 0 receives it.
struct survey_entry {
  bool ok = false;
  std::string text;    ///< what the model returned, or its error's message
  int rank = -1;       ///< the rank that ran it
  double seconds = 0;  ///< its wall time
};

/// Runs model(k) for k = 0 .. n-1 over the ranks of comm, each rank taking
/// the next model when it is free (see the header). model(k) returns a
/// string (a summary row, say); if it throws, the entry holds the message
/// and ok = false. Rank 0 gets all n entries in model order; the other
/// ranks an empty vector.
template <class F>
  requires std::is_invocable_r_v<std::string, F&, std::size_t>
std::vector<survey_entry> survey(std::size_t n, F&& model, MPI_Comm comm = MPI_COMM_WORLD) {
  const int me = rank(comm);
  // The counter lives in a window MPI allocates (MPI_Win_allocate: shared
  // memory within a node, RDMA-capable memory across nodes), set to 0 by
  // rank 0 before any rank reads it.
  long long* counter = nullptr;
  MPI_Win win;
  MPI_Win_allocate(me == 0 ? MPI_Aint(sizeof(long long)) : 0, int(sizeof(long long)), MPI_INFO_NULL, comm, &counter,
                   &win);
  if (me == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, win);
    *counter = 0;
    MPI_Win_unlock(0, win);
  }
  MPI_Barrier(comm);
  std::vector<double> mine;  // per model run here: k, ok, rank, seconds, length, then the text's bytes
  std::string texts;
  for (;;) {
    const long long one = 1;
    long long k = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, win);
    MPI_Fetch_and_op(&one, &k, MPI_LONG_LONG, 0, 0, MPI_SUM, win);
    MPI_Win_unlock(0, win);
    if (k < 0 || std::size_t(k) >= n) break;
    survey_entry e;
    e.rank = me;
    const auto w0 = std::chrono::steady_clock::now();
    try {
      e.text = model(std::size_t(k));
      e.ok = true;
    } catch (const std::exception& x) {
      e.text = x.what();
    }
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    for (double v : {double(k), double(e.ok), double(e.rank), e.seconds, double(e.text.size())}) mine.push_back(v);
    for (unsigned char c : e.text) mine.push_back(double(c));
  }
  MPI_Win_free(&win);
  const auto all = detail::gather_doubles(mine, comm, 0, false);
  std::vector<survey_entry> out;
  if (me != 0) return out;
  out.resize(n);
  for (std::size_t i = 0; i < all.size();) {
    const auto k = std::size_t(all[i]);
    survey_entry& e = out.at(k);
    e.ok = all[i + 1] != 0, e.rank = int(all[i + 2]), e.seconds = all[i + 3];
    const auto len = std::size_t(all[i + 4]);
    i += 5;
    e.text.resize(len);
    for (std::size_t j = 0; j < len; ++j) e.text[j] = char((unsigned char)(all[i + j]));
    i += len;
  }
  return out;
}

}  // namespace mpi

KEELER_NAMESPACE_END
