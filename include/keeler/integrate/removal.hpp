// keeler/integrate/removal.hpp — removal conditions for test particles, shared
// by the integrators, and the record each removal leaves.
//
// A removal rule is a small, default-constructible value type (concept
// removal_rule):
//
//   | expression                                 | meaning                                   |
//   |--------------------------------------------|-------------------------------------------|
//   | R{}                                        | a rule with its defaults                  |
//   | r.flag(field, particles, cause, body)      | sets cause[i] (and body[i], the planet    |
//   |                                            | for a Hill-sphere removal) where the rule |
//   |                                            | removes particle i and cause[i] is still  |
//   |                                            | removal_cause::none                       |
//
// Rules compose with removal_rules<R...> (checked in order; the first rule
// that fires names the cause); removal_rules<> = no_removal removes nothing
// and is every integrator's default. The paper's pair — a planet's Hill
// sphere or beyond r_max — is hill_or_distance_removal, made by
// keeler::hill_or_distance(r_max). Positions are in the field's frame; body
// 0 of the field is the star. Every integrator checks the rules after each
// step and records each removal in one removal_record type.
#pragma once

#include <keeler/core/body_field.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/instruction_set.hpp>
#include <keeler/core/vector.hpp>

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <vector>
#include <string_view>
#include <tuple>
#include <utility>

KEELER_NAMESPACE_BEGIN

/// Why a particle was removed.
enum class removal_cause : std::uint8_t {
  none = 0,
  hill_sphere = 1,     ///< entered a planet's Hill sphere
  beyond_r_max = 2,    ///< went farther than r_max from the star
  solver_failure = 3,  ///< the Kepler solver could not advance it
  other = 4,           ///< a rule of the user's own (docs/extending.md)
};

/// A short name for a cause ("hill_sphere", ...).
constexpr std::string_view name(removal_cause c) {
  switch (c) {
    case removal_cause::none:
      return "none";
    case removal_cause::hill_sphere:
      return "hill_sphere";
    case removal_cause::beyond_r_max:
      return "beyond_r_max";
    case removal_cause::solver_failure:
      return "solver_failure";
    case removal_cause::other:
      return "other";
  }
  return "unknown";
}

/// What is kept of a removed particle: its id and beta, the time and cause,
/// and its heliocentric state at that time (au, au/yr).
template <class T = double>
struct removal_record {
  std::int64_t id = 0;
  T t = T(0);
  removal_cause cause = removal_cause::none;
  std::int32_t body = -1;  ///< the planet for hill_sphere (index in the field), else -1
  cartesian_state<T> heliocentric;
  T beta = T(0);
};

namespace detail {
/// Records in the order of the run (by time in the direction dir = +-1,
/// then id): the order every integrator reports them in.
template <class T>
void sort_removals(std::vector<removal_record<T>>& r, T dir) {
  std::sort(r.begin(), r.end(),
            [dir](const auto& a, const auto& b) { return a.t != b.t ? dir * a.t < dir * b.t : a.id < b.id; });
}
}  // namespace detail

/// Removes particles inside a planet's Hill sphere,
/// R_H = factor * (m_pl / (3 M_star))^(1/3) a_pl (the field's hill_radius
/// holds R_H with factor 1).
///
/// Checked where the particles are when the rule is applied (the end of a
/// step). With lookback > 0 (yr; set it to the step), a particle is also
/// removed if its track relative to the planet, drawn as a straight line
/// back from its present relative position and velocity, came within R_H
/// during the last lookback years: an approach between two step ends, like
/// swift's close-encounter check within a step. (With dt = 15000 d a
/// particle passing a Jupiter at 109 au moves a few au relative to it per
/// step, comparable to R_H = 5.6 au.)
template <class T = double>
struct hill_sphere_rule {
  static constexpr removal_cause cause = removal_cause::hill_sphere;
  T factor = T(1);
  T lookback = T(0);

  hill_sphere_rule() = default;
  explicit hill_sphere_rule(T f, T lookback_yr = T(0)) : factor(f), lookback(lookback_yr) {
    detail::require_finite("hill_sphere_rule", "factor", f);
    detail::require(f > T(0), "hill_sphere_rule", "factor", f, "must be > 0");
    detail::require_finite("hill_sphere_rule", "lookback", lookback_yr);
    detail::require(lookback_yr >= T(0), "hill_sphere_rule", "lookback", lookback_yr, "must be >= 0 (yr)");
  }

  void flag(const body_field<T>& field, const particle_view<T>& p, removal_cause* out, std::int32_t* body) const {
    for (std::size_t b = 1; b < field.size(); ++b) {
      const T rh = factor * field.hill_radius[b];
      if (!(rh > T(0))) continue;
      const T rh2 = rh * rh;
      const bool track = lookback > T(0) && b < field.velocity.size();
      const vec3<T> at = field.position[b], moving = track ? field.velocity[b] : vec3<T>::Zero();
      // Selects, not branches, in both loops: they vectorize. Compiled for
      // the CPU's instruction set (core/instruction_set.hpp).
      const std::int32_t bi = std::int32_t(b);
      detail::dispatch([&] {
        if (track)
          flag_tracks(p.n, p.x, p.y, p.z, p.vx, p.vy, p.vz, at, moving, rh2, lookback, bi, out, body);
        else
          flag_inside(p.n, p.x, p.y, p.z, at, rh2, bi, out, body);
      });
    }
  }

 private:
  // Inside the sphere now, or the straight track of the last `lookback`
  // years (back from the present relative position and velocity) passed
  // within it.
  [[gnu::always_inline]] static void flag_tracks(std::size_t n, const T* __restrict x, const T* __restrict y,
                                                 const T* __restrict z, const T* __restrict vx, const T* __restrict vy,
                                                 const T* __restrict vz, vec3<T> at, vec3<T> moving, T rh2, T lookback,
                                                 std::int32_t bi, removal_cause* __restrict out,
                                                 std::int32_t* __restrict body) {
    const T bx = at.x(), by = at.y(), bz = at.z(), bvx = moving.x(), bvy = moving.y(), bvz = moving.z();
    for (std::size_t i = 0; i < n; ++i) {
      const T dx = x[i] - bx, dy = y[i] - by, dz = z[i] - bz;
      const T wx = vx[i] - bvx, wy = vy[i] - bvy, wz = vz[i] - bvz;
      const T d2 = dx * dx + dy * dy + dz * dz;
      const T w2 = wx * wx + wy * wy + wz * wz, dw = dx * wx + dy * wy + dz * wz;
      // Closest approach at tau = -dw / w2 from now; in the past window if
      // -lookback <= tau <= 0, i.e. 0 <= dw <= lookback w2.
      const bool in_window = (dw >= T(0)) & (dw <= lookback * w2) & (w2 > T(0));
      const T dmin2 = d2 - dw * dw / (w2 > T(0) ? w2 : T(1));
      const bool inside = (d2 < rh2) | (in_window & (dmin2 < rh2));
      const bool set = inside & (out[i] == removal_cause::none);
      out[i] = set ? cause : out[i];
      body[i] = set ? bi : body[i];
    }
  }
  // Inside the sphere now.
  [[gnu::always_inline]] static void flag_inside(std::size_t n, const T* __restrict x, const T* __restrict y,
                                                 const T* __restrict z, vec3<T> at, T rh2, std::int32_t bi,
                                                 removal_cause* __restrict out, std::int32_t* __restrict body) {
    const T bx = at.x(), by = at.y(), bz = at.z();
    for (std::size_t i = 0; i < n; ++i) {  // vectorizes: Hill-sphere removal (tests/vectorize)
      const T dx = x[i] - bx, dy = y[i] - by, dz = z[i] - bz;
      const bool set = (dx * dx + dy * dy + dz * dz < rh2) & (out[i] == removal_cause::none);
      out[i] = set ? cause : out[i];
      body[i] = set ? bi : body[i];
    }
  }
};

/// Removes particles farther than r_max from the star (by default no
/// particle: r_max = infinity).
template <class T = double>
struct beyond_distance_rule {
  static constexpr removal_cause cause = removal_cause::beyond_r_max;
  T r_max = std::numeric_limits<T>::infinity();

  beyond_distance_rule() = default;
  explicit beyond_distance_rule(T r) : r_max(r) {
    detail::require(r > T(0), "beyond_distance_rule", "r_max", r, "must be > 0");
  }

  void flag(const body_field<T>& field, const particle_view<T>& p, removal_cause* out, std::int32_t*) const {
    const vec3<T> star = field.position[0];
    const T r2max = r_max * r_max;
    detail::dispatch([&] { flag_beyond(p.n, p.x, p.y, p.z, star, r2max, out); });  // core/instruction_set.hpp
  }

 private:
  [[gnu::always_inline]] static void flag_beyond(std::size_t n, const T* __restrict x, const T* __restrict y,
                                                 const T* __restrict z, vec3<T> star, T r2max,
                                                 removal_cause* __restrict out) {
    const T sx = star.x(), sy = star.y(), sz = star.z();
    for (std::size_t i = 0; i < n; ++i) {  // vectorizes: r_max removal (tests/vectorize)
      const T dx = x[i] - sx, dy = y[i] - sy, dz = z[i] - sz;
      const bool out_of_range = !(dx * dx + dy * dy + dz * dz <= r2max);  // NaN too
      // A select, not a conditional store: the loop vectorizes (the store
      // under an if kept it scalar).
      const bool set = out_of_range & (out[i] == removal_cause::none);
      out[i] = set ? cause : out[i];
    }
  }
};

/// Several rules, checked in order.
template <class... Rules>
struct removal_rules {
  std::tuple<Rules...> rules;

  removal_rules() = default;
  explicit removal_rules(Rules... rs)
    requires(sizeof...(Rules) > 0)
      : rules(std::move(rs)...) {}

  template <class T>
  void flag(const body_field<T>& field, const particle_view<T>& p, removal_cause* out, std::int32_t* body) const {
    std::apply([&](const auto&... r) { (r.flag(field, p, out, body), ...); }, rules);
  }
};

/// No removal at all (every integrator's default).
using no_removal = removal_rules<>;

/// The paper's removal (Chiang et al. 2009, sec. 3.1.1): inside a planet's
/// Hill sphere, or farther than r_max from the star.
template <class T = double>
using hill_or_distance_removal = removal_rules<hill_sphere_rule<T>, beyond_distance_rule<T>>;

/// hill_or_distance_removal with r_max (au) and, optionally, the Hill-sphere
/// check along each step's track (lookback, yr; see hill_sphere_rule).
template <class T = double>
hill_or_distance_removal<T> hill_or_distance(T r_max, T lookback = T(0)) {
  return hill_or_distance_removal<T>{hill_sphere_rule<T>{T(1), lookback}, beyond_distance_rule<T>{r_max}};
}

/// What a removal rule must provide (see the header's table).
template <class R, class T = double>
concept removal_rule = std::copy_constructible<R> && std::default_initializable<R> &&
                       requires(const R& r, const body_field<T>& f, const particle_view<T>& p, removal_cause* c,
                                std::int32_t* b) { r.flag(f, p, c, b); };

KEELER_NAMESPACE_END
