// keeler/core/detail/lane_select.hpp — a select that stays a select (and a
// floor that vectorizes, at the end).
//
// In a loop meant to vectorize over particles, `c ? a : b` is a branch to
// GCC's middle end: it sinks arithmetic that only one arm uses into that
// arm, and turns `x = ok ? new_x : x` into a conditional store with the
// computation of new_x inside it. Under -ftrapping-math (the default)
// if-conversion may not speculate floating-point arithmetic out of such a
// branch unless the target has masked operations (AVX-512), so with AVX2
// the whole loop stayed scalar (GCC 12: "not vectorized: control flow in
// loop"). lane_select does the choice with integer masks on the bits, which
// every SIMD target has, so nothing is conditional: both values are
// computed and one is kept.
#pragma once

#include <keeler/core/config.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <type_traits>

KEELER_NAMESPACE_BEGIN
namespace detail {

/// a where c, else b, bitwise; no branch for double and float. Masks =
/// false is the plain `c ? a : b`, for scalar code, where moving the values
/// to integer registers and back costs more than a branch (the same result).
template <bool Masks = true, class T>
[[gnu::always_inline]] inline T lane_select(bool c, T a, T b) {
  if constexpr (Masks && (std::is_same_v<T, double> || std::is_same_v<T, float>)) {
    using U = std::conditional_t<std::is_same_v<T, double>, std::uint64_t, std::uint32_t>;
    const U m = U(0) - U(c);
    return std::bit_cast<T>((m & std::bit_cast<U>(a)) | (~m & std::bit_cast<U>(b)));
  } else {
    return c ? a : b;
  }
}

/// -a where c, else a (a sign flip by the sign bit for double and float).
template <bool Masks = true, class T>
[[gnu::always_inline]] inline T lane_negate_if(bool c, T a) {
  if constexpr (Masks && (std::is_same_v<T, double> || std::is_same_v<T, float>)) {
    using U = std::conditional_t<std::is_same_v<T, double>, std::uint64_t, std::uint32_t>;
    constexpr U sign = U(1) << (8 * sizeof(U) - 1);
    return std::bit_cast<T>(std::bit_cast<U>(a) ^ (U(c) * sign));
  } else {
    return c ? -a : a;
  }
}

/// std::floor(x), bitwise, in a form that vectorizes: GCC keeps std::floor
/// scalar under -ftrapping-math (the default; the rounding instruction could
/// raise "inexact"), but not std::nearbyint. The nearest integer, one less
/// where that is above x (by lane_select): exact for every x, whatever the
/// rounding mode (NaN and infinities pass through).
template <class T>
[[gnu::always_inline]] inline T lane_floor(T x) {
  const T r = std::nearbyint(x);
  return lane_select(r > x, r - T(1), r);
}

}  // namespace detail
KEELER_NAMESPACE_END
