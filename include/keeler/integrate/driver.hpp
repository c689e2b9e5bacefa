// keeler/integrate/driver.hpp — what every integrator shares, written once:
// the parts kept from construction (planetary system, options, force
// policy, removal rules) and their accessors, the removal records of all
// calls, the checks every call makes, the checkpoint fingerprint with the
// integrator's kind named, and the sum of per-thread statistics.
//
// An integrator derives from integrator_driver and adds its algorithm:
//
//   template <planetary_system System, class Force, class Removal>
//   class my_integrator : public integrator_driver<my_integrator_options<typename System::scalar_type>,
//                                                  System, Force, Removal> { ... };
//
// docs/extending.md, "An integrator", builds one.
#pragma once

#include <keeler/core/config.hpp>
#include <keeler/core/error.hpp>
#include <keeler/integrate/integrator.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/systems/planetary_system.hpp>

#include <span>
#include <utility>
#include <vector>

KEELER_NAMESPACE_BEGIN

/// The parts of an integrator that do not depend on its algorithm.
template <class Options, class System, class Force, class Removal>
class integrator_driver {
 public:
  using scalar_type = typename System::scalar_type;
  using system_type = System;
  using force_type = Force;
  using removal_type = Removal;
  using options_type = Options;

  const Options& options() const noexcept { return opt_; }
  const Force& force() const noexcept { return force_; }
  const Removal& removal() const noexcept { return removal_; }
  /// The planetary system (for an integrator that carries its planets, as
  /// integrated to the end of the last call).
  const System& system() const noexcept { return system_; }
  /// Removals of every call so far, in the order of each run (time, id).
  const std::vector<removal_record<scalar_type>>& removals() const noexcept { return removals_; }

 protected:
  using T = scalar_type;

  integrator_driver(System system, Options options, Force force, Removal removal)
      : system_(std::move(system)), opt_(options), force_(std::move(force)), removal_(std::move(removal)) {}

  /// The fingerprint of a checkpoint (ensemble.hpp): the kind, then the
  /// integrator's own settings, then the system's masses.
  std::vector<double> fingerprint_of(integrator_kind kind, const std::vector<double>& settings) const {
    std::vector<double> f = {double(int(kind))};
    f.insert(f.end(), settings.begin(), settings.end());
    const auto m = detail::system_masses(system_);
    f.insert(f.end(), m.begin(), m.end());
    return f;
  }

  /// A call's removals, sorted into the order of its run (dir = +-1), after
  /// those of the calls before.
  void record_removals(std::vector<removal_record<T>> fresh, T dir) {
    detail::sort_removals(fresh, dir);
    removals_.insert(removals_.end(), fresh.begin(), fresh.end());
  }

  System system_;
  Options opt_;
  Force force_;
  Removal removal_;
  std::vector<removal_record<T>> removals_;
};

namespace detail {

/// The checks of every integrate() call's span.
template <class T>
void check_span(const char* where, T t0, T t1) {
  require_finite(where, "t0", t0);
  require_finite(where, "t1", t1);
}

/// The check of every integrator's options.threads.
inline void check_threads(const char* where, unsigned threads) {
  require(threads >= 1, where, "options.threads", threads, "must be >= 1");
}

/// The sum of the threads' (or chunks') statistics (Stats has +=).
template <class Stats>
Stats sum_stats(std::span<const Stats> parts) {
  Stats total{};
  for (const auto& s : parts) total += s;
  return total;
}

}  // namespace detail

KEELER_NAMESPACE_END
