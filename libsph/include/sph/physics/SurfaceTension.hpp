#pragma once
// Surface-tension models, selected at run time from constant/physicalProperties
//
//   surfaceTension { type csf; sigma 0.072; }
//
// (as OpenFOAM keeps sigma with the fluid's properties). A model computes an acceleration from
// the pair data of the current step; it builds its own corrected operators from the case's
// `correction` (system/sphSchemes), so that normals and curvature use the same correction as
// the rest of the scheme. Models implement one template for all dimensions through
// SurfaceTensionOf (as corrections and function objects do):
//
//   class Csf : public SurfaceTensionOf<Csf> {
//   public:
//       Csf(const Dictionary& dict, const Dictionary& correction);
//       template <int Dim>
//       void accelerate(FluidSystem<Dim>&, const PairData<Dim>&, std::vector<Vec<Dim>>&);
//   };
//   const Register<SurfaceTension, Csf> reg{"csf", "Continuum surface force (Brackbill 1992)"};
//
// The solvers see a model through SurfaceForce<Dim> (surfaceTensionForce below).
// Keywords every model reads: type, sigma (N/m, > 0).
#include "sph/case/Case.hpp"
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Registry.hpp"
#include "sph/physics/SurfaceForce.hpp"

#include <memory>
#include <string>
#include <vector>

namespace sph {

class SPH_EXPORT SurfaceTension {
public:
    // (the model's dictionary, system/sphSchemes `correction`)
    using Registry = sph::Registry<SurfaceTension, const Dictionary&, const Dictionary&>;
    static Registry& registry();
    static std::unique_ptr<SurfaceTension> New(const Dictionary& dict, const Dictionary& correction);
    // constant/physicalProperties `surfaceTension` (required) with system/sphSchemes `correction`.
    static std::unique_ptr<SurfaceTension> New(Case& c);

    explicit SurfaceTension(const Dictionary& dict);
    virtual ~SurfaceTension() = default;

    const std::string& type() const { return type_; }
    Real sigma() const { return sigma_; }

    // Capillary time-step limit (Brackbill et al. 1992; Morris 2000; methods-reference §3.5):
    // dt <= 0.25 sqrt(rho h^3 / (2 pi sigma)), the period of the shortest capillary wave that the
    // particles resolve.
    virtual Real stableStep(Real rho0, Real h) const;

    virtual void addAcceleration(FluidSystem<1>& s, const PairData<1>& p, std::vector<Vec<1>>& a) = 0;
    virtual void addAcceleration(FluidSystem<2>& s, const PairData<2>& p, std::vector<Vec<2>>& a) = 0;
    virtual void addAcceleration(FluidSystem<3>& s, const PairData<3>& p, std::vector<Vec<3>>& a) = 0;

private:
    std::string type_;
    Real sigma_;
};

template <class Model>
class SurfaceTensionOf : public SurfaceTension {
public:
    using SurfaceTension::SurfaceTension;
    void addAcceleration(FluidSystem<1>& s, const PairData<1>& p, std::vector<Vec<1>>& a) override
    {
        static_cast<Model&>(*this).template accelerate<1>(s, p, a);
    }
    void addAcceleration(FluidSystem<2>& s, const PairData<2>& p, std::vector<Vec<2>>& a) override
    {
        static_cast<Model&>(*this).template accelerate<2>(s, p, a);
    }
    void addAcceleration(FluidSystem<3>& s, const PairData<3>& p, std::vector<Vec<3>>& a) override
    {
        static_cast<Model&>(*this).template accelerate<3>(s, p, a);
    }
};

// A surface-tension model as the solver's per-step hook. The solver's correction weights are not
// used: the model computes the operators it needs itself.
template <int Dim>
class SurfaceTensionForce : public SurfaceForce<Dim> {
public:
    explicit SurfaceTensionForce(std::unique_ptr<SurfaceTension> model) : model_(std::move(model)) {}
    const SurfaceTension& model() const { return *model_; }
    Real stableStep(Real rho0, Real h) const override { return model_->stableStep(rho0, h); }
    void addAcceleration(FluidSystem<Dim>& s, const PairData<Dim>& pairs, const Weights<Dim>*,
                         std::vector<Vec<Dim>>& acceleration) override
    {
        model_->addAcceleration(s, pairs, acceleration);
    }

private:
    std::unique_ptr<SurfaceTension> model_;
};

} // namespace sph
