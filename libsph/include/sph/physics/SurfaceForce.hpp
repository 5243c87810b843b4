#pragma once
// A force that the flow solver adds after its pair loop, once per step (surface tension).
// It receives the pair data and, when the case uses a matrix correction, its weights, so that
// normals and curvature are computed with the same corrected operators.
#include "sph/corrections/PairData.hpp"
#include "sph/physics/FluidSystem.hpp"

#include <vector>

namespace sph {

template <int Dim>
class SurfaceForce {
public:
    virtual ~SurfaceForce() = default;
    // Its own time-step limit (capillary), +inf if none.
    virtual Real stableStep(Real rho0, Real h) const = 0;
    virtual void addAcceleration(FluidSystem<Dim>& s, const PairData<Dim>& pairs,
                                 const Weights<Dim>* weights, std::vector<Vec<Dim>>& acceleration) = 0;
};

} // namespace sph
