#pragma once
// The state a flow solver advances and function objects observe: the fluid particles, the fixed
// wall particles (possibly none), the time, and the constants of the case.
#include "sph/core/Types.hpp"
#include "sph/particles/ParticleSet.hpp"
#include "sph/particles/Periodicity.hpp"

namespace sph {

template <int Dim>
struct FluidSystem {
    ParticleSet<Dim> fluid{"fluid"};
    ParticleSet<Dim> wall{"wall"};

    Real time = 0.0;
    Index step = 0;
    Real dt = 0.0;

    Real dx = 0.0;                          // initial particle spacing (system/particleDict)
    Real rho0 = 1000.0;                     // reference density (constant/physicalProperties)
    Vec<Dim> gravity = Vec<Dim>::Zero();    // constant/g
    Periodicity<Dim> periodic;              // system/particleDict periodic, domain (default none)
};

} // namespace sph
