// keeler/integrate/integrator.hpp — the integrator concept: what every
// integrator of keeler provides, and so what the drivers of long runs
// (run_checkpointed, mpi::run_distributed) may rely on.
//
//   | expression                         | meaning                                           |
//   |------------------------------------|---------------------------------------------------|
//   | I::scalar_type, I::system_type,    | the scalar, the planetary system, the options     |
//   | I::options_type, I::stats_type     | struct and what one integrate() call counts        |
//   | I::kind                            | integrator_kind: named in every checkpoint         |
//   | I::carries_planets                 | constexpr bool: integrate() moves system() to t1   |
//   | i.integrate(batch, t0, t1[, obs])  | advances the heliocentric batch in place           |
//   | i.removals()                       | every removal so far, in the order of each run     |
//   | i.system()                         | the planetary system                               |
//   | i.fingerprint()                    | what identifies the setup in a checkpoint          |
//   | i.reset_system(s)                  | only if carries_planets: planets read back from a  |
//   |                                    | checkpoint                                         |
//
// An integrator that carries its planets (the Wisdom-Holman map with
// nbody_planets: the planets are part of its state) leaves system() at the
// end of each call, and a checkpoint must store them; one that does not
// (Bulirsch-Stoer, which tabulates nbody_planets from their initial state,
// or any integrator with an ephemeris) keeps system() as it was given, and
// a resumed run rebuilds what it needs from it.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/removal.hpp>

#include <concepts>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// Which integrator wrote a checkpoint: the first number of its fingerprint.
enum class integrator_kind : int { wisdom_holman = 1, bulirsch_stoer = 2 };

template <class I>
concept integrator = requires(I& i, particle_batch<typename I::scalar_type>& b, typename I::scalar_type t) {
  typename I::scalar_type;
  typename I::system_type;
  typename I::options_type;
  typename I::stats_type;
  { I::kind } -> std::convertible_to<integrator_kind>;
  { I::carries_planets } -> std::convertible_to<bool>;
  { i.integrate(b, t, t) } -> std::same_as<typename I::stats_type>;
  { i.integrate(b, t, t, no_observer{}) } -> std::same_as<typename I::stats_type>;
  { i.removals() } -> std::convertible_to<const std::vector<removal_record<typename I::scalar_type>>&>;
  { i.system() } -> std::convertible_to<const typename I::system_type&>;
  { i.fingerprint() } -> std::same_as<std::vector<double>>;
} && (!I::carries_planets || requires(I& i, typename I::system_type s) { i.reset_system(std::move(s)); });

KEELER_NAMESPACE_END
