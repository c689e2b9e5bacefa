// keeler/core/particle_batch.hpp — a structure-of-arrays batch of particles.
//
// The integrators' hot loops run over particles, so positions and velocities
// are stored as six contiguous arrays (x, y, z, vx, vy, vz), 64-byte aligned,
// and every kernel is a plain loop over an index that the compiler vectorizes.
// Each particle carries an integer id that never changes, so results can be
// reported (and compared) by id whatever the order of the batch.
//
// Per-particle physical parameters travel with the particles, not with the
// integrators: beta, the ratio of radiation pressure to the star's gravity
// (Burns, Lamy & Soter 1979; 0 for a parent body), is a seventh array, read
// by the force policies that use it (radiation_force) and by the tools that
// refer a grain's orbit to G M (1 - beta) (disk/grains.hpp). A batch of
// grains of many sizes is one batch and one run.
//
// State per particle: 6 scalars + beta + one 64-bit id (64 bytes for double).
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/vector.hpp>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <new>
#include <string>
#include <vector>

KEELER_NAMESPACE_BEGIN

namespace detail {
/// Minimal allocator giving 64-byte (cache line, AVX-512 register) alignment.
template <class T>
struct aligned_allocator {
  using value_type = T;
  static constexpr std::align_val_t alignment{64};
  aligned_allocator() = default;
  template <class U>
  aligned_allocator(const aligned_allocator<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), alignment)); }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, alignment); }
  template <class U>
  bool operator==(const aligned_allocator<U>&) const noexcept {
    return true;
  }
};
}  // namespace detail

/// Contiguous, aligned storage for one coordinate of every particle.
template <class T>
using aligned_vector = std::vector<T, detail::aligned_allocator<T>>;

/// Structure-of-arrays batch of particles: positions, velocities and ids.
///
///   keeler::particle_batch<> batch;
///   batch.push_back(7, {130.0, 0.0, 0.0}, {0.0, 0.83, 0.0});
///   auto s = batch.state(0);   // cartesian_state<double>
template <class T = double>
class particle_batch {
 public:
  using scalar_type = T;
  using id_type = std::int64_t;

  particle_batch() = default;

  /// Number of particles.
  std::size_t size() const noexcept { return id_.size(); }
  bool empty() const noexcept { return id_.empty(); }

  /// Reserves room for n particles in every array.
  void reserve(std::size_t n) {
    for (auto* a : arrays()) a->reserve(n);
    id_.reserve(n);
  }

  /// Appends a particle; its state must be finite and beta finite and >= 0
  /// (beta >= 1: radiation pressure exceeds gravity, allowed; not every
  /// integrator can follow such a grain, and those that cannot say so).
  void push_back(id_type id, const vec3<T>& r, const vec3<T>& v, T beta = T(0)) {
    constexpr const char* where = "particle_batch::push_back";
    for (int k = 0; k < 3; ++k) {
      detail::require_finite(where, k == 0 ? "r.x" : k == 1 ? "r.y" : "r.z", r[k]);
      detail::require_finite(where, k == 0 ? "v.x" : k == 1 ? "v.y" : "v.z", v[k]);
    }
    detail::require_finite(where, "beta", beta);
    detail::require(beta >= T(0), where, "beta", beta, "must be >= 0 (radiation pressure / gravity)");
    x_.push_back(r.x()), y_.push_back(r.y()), z_.push_back(r.z());
    vx_.push_back(v.x()), vy_.push_back(v.y()), vz_.push_back(v.z());
    beta_.push_back(beta);
    id_.push_back(id);
  }
  void push_back(id_type id, const cartesian_state<T>& s, T beta = T(0)) { push_back(id, s.r, s.v, beta); }
  /// Appends particle i of another batch (id, state and beta).
  void push_back(const particle_batch& from, std::size_t i) {
    push_back(from.id(i), from.position(i), from.velocity(i), from.beta()[i]);
  }

  /// The i-th particle's position, velocity and both.
  vec3<T> position(std::size_t i) const { return {x_[i], y_[i], z_[i]}; }
  vec3<T> velocity(std::size_t i) const { return {vx_[i], vy_[i], vz_[i]}; }
  cartesian_state<T> state(std::size_t i) const { return {position(i), velocity(i)}; }
  id_type id(std::size_t i) const { return id_[i]; }

  /// Particles [first, last) as a new batch (copied array by array).
  particle_batch slice(std::size_t first, std::size_t last) const {
    detail::require(first <= last && last <= size(), "particle_batch::slice", "last", last,
                    "must satisfy first <= last <= size()");
    particle_batch out;
    auto& self = const_cast<particle_batch&>(*this);
    const auto from = self.arrays();
    const auto to = out.arrays();
    for (std::size_t a = 0; a < from.size(); ++a)
      to[a]->assign(from[a]->begin() + std::ptrdiff_t(first), from[a]->begin() + std::ptrdiff_t(last));
    out.id_.assign(id_.begin() + std::ptrdiff_t(first), id_.begin() + std::ptrdiff_t(last));
    return out;
  }

  /// Appends every particle of another batch (copied array by array).
  void append(const particle_batch& other) {
    auto& o = const_cast<particle_batch&>(other);
    const auto from = o.arrays();
    const auto to = arrays();
    for (std::size_t a = 0; a < to.size(); ++a) to[a]->insert(to[a]->end(), from[a]->begin(), from[a]->end());
    id_.insert(id_.end(), other.id_.begin(), other.id_.end());
  }

  /// Overwrites the i-th particle's state (its id and beta stay).
  void assign(std::size_t i, const cartesian_state<T>& s) {
    x_[i] = s.r.x(), y_[i] = s.r.y(), z_[i] = s.r.z();
    vx_[i] = s.v.x(), vy_[i] = s.v.y(), vz_[i] = s.v.z();
  }

  /// Removes every particle for which pred(i) is true, keeping the order of
  /// the others. pred sees indices of the batch as it was before the call
  /// (it is called once per index, in increasing order). The kept particles
  /// move run by run, a long run of each array by one block copy: a few
  /// removals among many particles cost a few copies, not a branch per
  /// particle and array (the Wisdom-Holman map compacts after every step
  /// that removes one).
  template <class Pred>
  std::size_t remove_if(Pred pred) {
    const std::size_t n = size();
    std::size_t out = 0, i = 0;
    while (i < n) {
      while (i < n && pred(i)) ++i;  // removed: [.., i)
      if (i == n) break;
      std::size_t j = i + 1;  // pred(i) is false: kept [i, j)
      while (j < n && !pred(j)) ++j;
      if (out != i) move_run(i, j, out);
      out += j - i;
      i = j + 1;  // pred(j) was true (or j == n)
    }
    for (auto* a : arrays()) a->resize(out);
    id_.resize(out);
    return n - out;
  }

  /// Raw arrays, for kernels. Each has size() elements.
  T* x() noexcept { return x_.data(); }
  T* y() noexcept { return y_.data(); }
  T* z() noexcept { return z_.data(); }
  T* vx() noexcept { return vx_.data(); }
  T* vy() noexcept { return vy_.data(); }
  T* vz() noexcept { return vz_.data(); }
  const T* x() const noexcept { return x_.data(); }
  const T* y() const noexcept { return y_.data(); }
  const T* z() const noexcept { return z_.data(); }
  const T* vx() const noexcept { return vx_.data(); }
  const T* vy() const noexcept { return vy_.data(); }
  const T* vz() const noexcept { return vz_.data(); }
  /// Each particle's beta (radiation pressure / the star's gravity).
  T* beta() noexcept { return beta_.data(); }
  const T* beta() const noexcept { return beta_.data(); }
  const id_type* ids() const noexcept { return id_.data(); }
  /// Whether any particle has beta != 0.
  bool any_beta() const noexcept {
    for (const T b : beta_)
      if (b != T(0)) return true;
    return false;
  }

 private:
  // Particles [i, j) to [out, out + j - i), out < i: a long run by one block
  // copy per array, a short one particle by particle (where a call per run
  // and array would cost more than the moves: removals come dense early in
  // a run). Not inlined: inlined into the map's step loop it made GCC 12's
  // code of that loop slower.
  [[gnu::noinline]] void move_run(std::size_t i, std::size_t j, std::size_t out) {
    if (j - i >= 64) {
      for (auto* a : arrays()) std::copy(a->data() + i, a->data() + j, a->data() + out);
      std::copy(id_.data() + i, id_.data() + j, id_.data() + out);
      return;
    }
    for (std::size_t k = i; k < j; ++k, ++out) {
      x_[out] = x_[k], y_[out] = y_[k], z_[out] = z_[k];
      vx_[out] = vx_[k], vy_[out] = vy_[k], vz_[out] = vz_[k];
      beta_[out] = beta_[k];
      id_[out] = id_[k];
    }
  }

  std::array<aligned_vector<T>*, 7> arrays() { return {&x_, &y_, &z_, &vx_, &vy_, &vz_, &beta_}; }

  aligned_vector<T> x_, y_, z_, vx_, vy_, vz_, beta_;
  std::vector<id_type> id_;
};

KEELER_NAMESPACE_END
