// keeler/core/detail/eigen.hpp — Eigen, included once for all of keeler,
// with one GCC false positive silenced at its source.
//
// GCC 12 with AVX-512 reports ~400 "may be used uninitialized" warnings
// inside Eigen's dynamic-size matrix kernels (GEMV, GEMM packing, QR), at
// the _mm256_undefined_pd() of its own intrinsics headers (GCC bug 105593):
// the middle end issues them where system-header suppression does not
// reach. GCC tracks diagnostic pragmas by source location, so ignoring that
// one warning while the intrinsics and Eigen are first read applies to
// their lines only; keeler's own code keeps every warning (-Wall -Wextra
// -Wpedantic, -Werror in CI). A program that includes <immintrin.h> or
// Eigen before keeler gets GCC's warnings as it would without keeler.
#pragma once

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>
#include <Eigen/Core>
#include <Eigen/Dense>
#include <Eigen/Geometry>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
