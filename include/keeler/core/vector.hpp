// keeler/core/vector.hpp — small fixed-size vector types on Eigen, and the
// Cartesian state of one body.
#pragma once

#include <keeler/core/config.hpp>

#include <keeler/core/detail/eigen.hpp>

KEELER_NAMESPACE_BEGIN

/// A 3-vector of scalar T (position in au, velocity in au/yr, ...).
template <class T = double>
using vec3 = Eigen::Matrix<T, 3, 1>;

/// Position and velocity of one body (au, au/yr unless said otherwise).
template <class T = double>
struct cartesian_state {
  vec3<T> r = vec3<T>::Zero();
  vec3<T> v = vec3<T>::Zero();
};

KEELER_NAMESPACE_END
