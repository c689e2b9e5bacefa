// keeler/keeler.hpp — the umbrella header: includes every public header but
// the optional MPI layer (keeler/parallel/mpi.hpp, which needs <mpi.h>).
#pragma once

#include <keeler/core/anomaly.hpp>
#include <keeler/core/config.hpp>
#include <keeler/core/constants.hpp>
#include <keeler/core/elements.hpp>
#include <keeler/core/error.hpp>
#include <keeler/core/kepler_drift.hpp>
#include <keeler/core/particle_batch.hpp>
#include <keeler/core/random.hpp>
#include <keeler/core/vector.hpp>
#include <keeler/disk/eccentric_grid.hpp>
#include <keeler/disk/grains.hpp>
#include <keeler/disk/optical_depth.hpp>
#include <keeler/disk/wire_binning.hpp>
#include <keeler/forces/fixed_orbits.hpp>
#include <keeler/forces/force.hpp>
#include <keeler/forces/planetary_system.hpp>
#include <keeler/forces/point_mass_gravity.hpp>
#include <keeler/forces/radiation.hpp>
#include <keeler/integrate/bulirsch_stoer.hpp>
#include <keeler/integrate/bulirsch_stoer_parts.hpp>
#include <keeler/integrate/ensemble.hpp>
#include <keeler/integrate/observer.hpp>
#include <keeler/integrate/planet_ephemeris.hpp>
#include <keeler/integrate/removal.hpp>
#include <keeler/integrate/wisdom_holman.hpp>
#include <keeler/io/checkpoint.hpp>
#include <keeler/io/csv.hpp>
#include <keeler/io/npy.hpp>
#include <keeler/io/replace_file.hpp>
#include <keeler/secular/forced_orbit.hpp>
#include <keeler/secular/laplace_coefficients.hpp>
#include <keeler/secular/laplace_lagrange.hpp>
