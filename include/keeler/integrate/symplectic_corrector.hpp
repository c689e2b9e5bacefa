// keeler/integrate/symplectic_corrector.hpp — the symplectic correctors of
// Wisdom, Holman & Touma (1996) for the Wisdom-Holman map, as sequences of
// Kepler drifts and interaction kicks.
//
// References: Wisdom, Holman & Touma (1996), "Symplectic correctors", Fields
// Inst. Commun. 10, 217 (the correctors and their coefficients); Wisdom
// (2006), AJ 131, 2294; Rein & Tamayo (2015), MNRAS 452, 376 (WHFast, which
// offers the same orders).
//
// The map M (step h) and the exact flow differ at O(eps h^2), eps the
// planets' mass ratio. A corrector is a near-identity transformation C
// with C^-1 M^N C equal to the exact flow over N steps up to O(eps h^n) +
// O(eps^2 h^2), n its order: the map runs on mapping coordinates
// y = C(x) and the state is read out as x = C^-1(y). The map itself is
// unchanged, so a corrector costs only its own drifts and kicks, paid where
// the state enters the map and where it is read out.
//
// WHT96 build C from the operator Z(a, b) = K(a) I(-b) K(-2a) I(b) K(a)
// (K: Kepler drift, I: interaction kick, applied left to right), with
// a_k = k sqrt(7/40) h and b from their table; C is symmetric in a, and
// reversing the sign of every b gives exactly the inverse map. Those
// correctors are written for the drift-kick-drift map; keeler's map is
// kick-drift-kick, which is the same map conjugated by S = K(h/2) then
// I(h/2): KDK^N = S DKD^N S^-1. So the entry into mapping coordinates is
// C, then S; the exit is S^-1, then C^-1 (corrector_entry, corrector_exit).
// S advances the mapping state half a step: a kick of the kick-drift-kick
// chain at its step end k acts where the drift-kick-drift map's kick k
// does, at t0 + (k + 1/2) h. With planets from an ephemeris, the map takes
// them at those times (docs/wisdom_holman.md, "Symplectic correctors").
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>

#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// The corrector orders the map offers (0: none), those of WHT96 and WHFast.
inline constexpr std::array<unsigned, 6> symplectic_corrector_orders = {0, 3, 5, 7, 11, 17};

/// Whether `order` is one of symplectic_corrector_orders.
constexpr bool is_symplectic_corrector_order(unsigned order) noexcept {
  for (const unsigned o : symplectic_corrector_orders)
    if (o == order) return true;
  return false;
}

/// One operation of a corrector: a Kepler drift or an interaction kick of
/// the given (signed) length of time.
template <class T>
struct corrector_op {
  enum class kind { drift, kick } what;
  T length;
};

namespace detail {

/// The b coefficients of the order-n corrector (WHT96), in units of the
/// step, for Z(a_1) .. Z(a_m); the corrector applies Z(-a_m, -b_m) ..
/// Z(-a_1, -b_1), then Z(a_1, b_1) .. Z(a_m, b_m).
inline std::span<const double> corrector_b(unsigned order) {
  // WHT96 list the third order's b with the opposite sign, for Z(a_1, b)
  // applied before Z(-a_1, -b); written here in the order of the others.
  static constexpr double b3[] = {0.024900596027799867499350357910273437184309981229127};
  static constexpr double b5[] = {0.041500993379666445832250596517122395307183302048545,
                                  -0.0083001986759332891664501193034244790614366604097090};
  static constexpr double b7[] = {0.053964399093127498721765893493510877532452806339655,
                                  -0.018270923246702131478062356884535264841652263842597,
                                  0.0024926811426922105779030593952776964450539008582219};
  static constexpr double b11[] = {
      0.072593394748842738674253180742744961827622366521517, -0.038121613681288650508647613260247372125243616270670,
      0.012309078592019946317544564763237909911330686448336, -0.0023487215292295354188307328851055489876255097419754,
      0.00020361579647854651301632818774633716473696537436847};
  static constexpr double b17[] = {0.093056103771425958591541059067553547100903397724386,
                                   -0.065192863576377893658290760803725762027864651086787,
                                   0.032422198864713580293681523029577130832258806467604,
                                   -0.012071760822342291062449751726959664253913904872527,
                                   0.0033132577069380655655490196833451994080066801611459,
                                   -0.00063599983075817658983166881625078545864140848560259,
                                   0.000076436355227935738363241846979413475106795392377415,
                                   -0.0000043347415473373580190650223498124944896789841432241};
  switch (order) {
    case 3:
      return b3;
    case 5:
      return b5;
    case 7:
      return b7;
    case 11:
      return b11;
    case 17:
      return b17;
    default:
      return {};
  }
}

/// Appends a drift, merged into the drift before it if the last operation
/// is one (a Z ends and the next begins with a drift).
template <class T>
void append_drift(std::vector<corrector_op<T>>& ops, T a) {
  if (!ops.empty() && ops.back().what == corrector_op<T>::kind::drift)
    ops.back().length += a;
  else
    ops.push_back({corrector_op<T>::kind::drift, a});
}

template <class T>
void append_z(std::vector<corrector_op<T>>& ops, T a, T b) {
  using op = corrector_op<T>;
  append_drift(ops, a);
  ops.push_back({op::kind::kick, -b});
  append_drift(ops, T(-2) * a);
  ops.push_back({op::kind::kick, b});
  append_drift(ops, a);
}

/// The transformation into the drift-kick-drift map's coordinates (sign
/// +1) or out of them (sign -1, its exact inverse), of the given order for
/// step h. Its generator, to first order in the kicks, is
/// -4 sign sum_k b_k a_k ({A, B} + ...) = -sign h^2 / 24 {A, B} + ...:
/// the term that removes the map's leading O(eps h^2) error.
template <class T>
std::vector<corrector_op<T>> corrector_ops(unsigned order, T h, int sign) {
  std::vector<corrector_op<T>> ops;
  const auto b = corrector_b(order);
  const T a1 = std::sqrt(T(7) / T(40)) * h, s = T(sign);
  const std::size_t m = b.size();
  for (std::size_t k = m; k >= 1; --k) append_z(ops, -T(k) * a1, -s * T(b[k - 1]) * h);
  for (std::size_t k = 1; k <= m; ++k) append_z(ops, T(k) * a1, s * T(b[k - 1]) * h);
  return ops;
}

}  // namespace detail

/// Into the kick-drift-kick map's coordinates: C, then the half drift and
/// half kick S (see the header comment). Empty for order 0.
template <class T>
std::vector<corrector_op<T>> corrector_entry(unsigned order, T h) {
  if (order == 0) return {};
  auto ops = detail::corrector_ops(order, h, +1);
  detail::append_drift(ops, h / T(2));
  ops.push_back({corrector_op<T>::kind::kick, h / T(2)});
  return ops;
}

/// Out of the map's coordinates at a step end (velocities synchronized):
/// S^-1, then C^-1. Empty for order 0.
template <class T>
std::vector<corrector_op<T>> corrector_exit(unsigned order, T h) {
  if (order == 0) return {};
  std::vector<corrector_op<T>> ops = {{corrector_op<T>::kind::kick, -h / T(2)}};
  detail::append_drift(ops, -h / T(2));
  for (const auto& o : detail::corrector_ops(order, h, -1))
    o.what == corrector_op<T>::kind::drift ? detail::append_drift(ops, o.length) : ops.push_back(o);
  return ops;
}

/// The furthest time a corrector's drifts reach from where it starts, in
/// units of |h| (an ephemeris must cover it beyond both ends of a run).
template <class T>
T corrector_reach(const std::vector<corrector_op<T>>& ops, T h) {
  T t = T(0), reach = T(0);
  for (const auto& o : ops)
    if (o.what == corrector_op<T>::kind::drift) t += o.length, reach = std::max(reach, std::abs(t));
  return h != T(0) ? reach / std::abs(h) : T(0);
}

KEELER_NAMESPACE_END
