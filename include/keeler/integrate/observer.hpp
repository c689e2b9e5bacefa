// keeler/integrate/observer.hpp — looking at the particles during a run:
// snapshots, time averages, trajectories.
//
// Every integrator's integrate(particles, t0, t1, observer) calls the
// observer at the times it requests within [t0, t1], in the order of the run
// (backward runs: decreasing times), each time with the surviving particles
// at that time: heliocentric, velocities synchronized, in input order, ids
// and beta as given. The observer does not change the run: results with an
// observer are bitwise those without (the integrators reach a requested time
// that is not one of their own step ends on a copy of the particles, see
// each integrator's header). An absent observer costs nothing.
//
//   | expression              | meaning                                            |
//   |-------------------------|----------------------------------------------------|
//   | o.times(t0, t1)         | std::vector<T>: the times wanted in [t0, t1]       |
//   | o(t, particles)         | called with const particle_batch<T>& at time t     |
//
//   auto snapshots = keeler::observe_every(1000.0, [&](double t, const keeler::particle_batch<>& p) { ... });
//   bs.integrate(grains, 0.0, 1e5, snapshots);
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/particle_batch.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// What an observer must provide (see the header's table).
template <class O, class T = double>
concept observer = requires(O& o, T t, const particle_batch<T>& p) {
  { o.times(t, t) } -> std::same_as<std::vector<T>>;
  o(t, p);
};

/// No observer: no times, no cost.
struct no_observer {
  static constexpr bool active = false;
  template <class T>
  std::vector<T> times(T, T) const {
    return {};
  }
  template <class T>
  void operator()(T, const particle_batch<T>&) const {}
};

/// Calls f(t, particles) at the given times (those within [t0, t1] of each
/// integrate call).
template <class T, class F>
struct observer_at {
  std::vector<T> at;
  F f;
  std::vector<T> times(T t0, T t1) const {
    std::vector<T> out;
    for (const T t : at)
      if (t >= std::min(t0, t1) && t <= std::max(t0, t1)) out.push_back(t);
    return out;
  }
  void operator()(T t, const particle_batch<T>& p) { f(t, p); }
};

/// Calls f(t, particles) every `interval` from each call's t0 (t0 included,
/// and t1 if it falls on the grid).
template <class T, class F>
struct observer_every {
  T interval;
  F f;
  std::vector<T> times(T t0, T t1) const {
    std::vector<T> out;
    const T span = std::abs(t1 - t0), dir = t1 >= t0 ? T(1) : T(-1);
    const auto n = static_cast<std::size_t>(std::floor(span / interval * (T(1) + T(1e-12))));
    for (std::size_t k = 0; k <= n; ++k)
      out.push_back(k == n && std::abs(T(k) * interval - span) <= T(1e-12) * span ? t1 : t0 + dir * T(k) * interval);
    return out;
  }
  void operator()(T t, const particle_batch<T>& p) { f(t, p); }
};

template <class T, class F>
observer_at<T, F> observe_at(std::vector<T> times, F f) {
  for (const T t : times) detail::require_finite("observe_at", "time", t);
  return {std::move(times), std::move(f)};
}

template <class T, class F>
observer_every<T, F> observe_every(T interval, F f) {
  detail::require_finite("observe_every", "interval", interval);
  detail::require(interval > T(0), "observe_every", "interval", interval, "must be > 0 (yr)");
  return {interval, std::move(f)};
}

namespace detail {
/// The observer's times for a call over [t0, t1], within it, in the order
/// of the run, without repeats.
template <class T, class O>
std::vector<T> observation_times(O& o, T t0, T t1) {
  std::vector<T> ts;
  if constexpr (requires { requires !O::active; }) {
    return ts;
  } else {
    ts = o.times(t0, t1);
    for (const T t : ts) require_finite("observer", "time", t);
    std::erase_if(ts, [&](T t) { return t < std::min(t0, t1) || t > std::max(t0, t1); });
    if (t1 >= t0)
      std::sort(ts.begin(), ts.end());
    else
      std::sort(ts.begin(), ts.end(), std::greater<T>());
    ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
    return ts;
  }
}
}  // namespace detail

KEELER_NAMESPACE_END
