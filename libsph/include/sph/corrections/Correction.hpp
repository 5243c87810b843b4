#pragma once
// Particle-approximation corrections (methods.md §2), selected at run time from
// `correction { type fpm; ... }` in system/sphSchemes: none (traditional SPH), cspm,
// kernelGradientCorrection, fpm, kgf, and the discontinuity-aware dsph, dfpm, kgfDsph and
// discontinuityAware (any correction + a cut).
//
// A correction turns PairData into Weights once per step (one virtual call per particle set,
// never per pair). Models implement one template for all dimensions through CorrectionOf:
//
//   class Fpm : public CorrectionOf<Fpm> {
//   public:
//       explicit Fpm(const Dictionary& dict);
//       template <int Dim, class Pairs>
//       void computeWeights(const PairData<Dim>&, const Pairs& pairs, Weights<Dim>&) const;
//   };
//   const Register<Correction, Fpm> reg{"fpm", "Finite particle method (Liu, Xie & Liu 2005)"};
//
// `pairs(k)` says whether pair k enters the sums (AllPairs or MaskedPairs, PairData.hpp): that is
// how a discontinuity cut reaches the model's per-particle routines without duplicated code. A
// model may also implement only computeWeights(const PairData<Dim>&, Weights<Dim>&); it is then
// cut through a filtered copy of the pair data (Correction::computeMasked).
// A model whose computeWeights is a template on its output as well,
//   template <int Dim, class Pairs, class Out> void computeWeights(const PairData<Dim>&, const Pairs&, Out&) const;
// with Out = Weights<Dim> or GradientOperators<Dim>, also gets computeOperators() (the compact
// gradient form solvers prefer); the per-particle routines of LocalApproximations.hpp come in
// both forms, so the model's fallback chain is written once.
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Registry.hpp"
#include "sph/core/ThreadBalance.hpp"
#include "sph/corrections/PairData.hpp"

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

namespace sph {

class SPH_EXPORT Correction {
public:
    using Registry = sph::Registry<Correction, const Dictionary&>;
    static Registry& registry();
    // Builds the correction named by dict's `type`; unknown types and keys are errors.
    static std::unique_ptr<Correction> New(const Dictionary& dict);

    explicit Correction(const Dictionary& dict);
    virtual ~Correction() = default;

    const std::string& type() const { return type_; }
    // KGF needs no kernel gradient: callers may skip computing it.
    virtual bool needsKernelGradient() const { return true; }
    // Plain SPH builds no matrices: solvers may take a cheaper path.
    virtual bool usesMatrices() const { return true; }
    // Whether its matrices read PairMoments::sumWVdd (KGF's symmetric second moment); a solver
    // may leave that sum out of the moments it accumulates otherwise.
    virtual bool usesSecondMoments() const { return true; }

    virtual void compute(const PairData<1>& p, Weights<1>& w) const = 0;
    virtual void compute(const PairData<2>& p, Weights<2>& w) const = 0;
    virtual void compute(const PairData<3>& p, Weights<3>& w) const = 0;

    // The same weights with the pairs k where keep[k] == 0 left out of every sum (their weights
    // are 0): the discontinuity cut. Models built on CorrectionOf pass the mask down to their
    // per-particle routines; this default (for other models) runs compute() on a copy of the pair
    // data with W, grad W and V zeroed on the cut pairs, equivalent for any model whose sums
    // carry V_j. A self pair is never cut.
    virtual void computeMasked(const PairData<1>& p, const PairMask& keep, Weights<1>& w) const;
    virtual void computeMasked(const PairData<2>& p, const PairMask& keep, Weights<2>& w) const;
    virtual void computeMasked(const PairData<3>& p, const PairMask& keep, Weights<3>& w) const;

    // The gradient part of the same weights in compact form (GradientOperators, PairData.hpp),
    // for solvers that need gradients only. False if the model has no compact form (the
    // discontinuity-aware models, plugins that only fill Weights): use compute() then.
    // Whether computeOperators gives the model's operators (it has a compact form); a solver may
    // then leave the per-pair arrays out of its pair data (PairData::momentsOnly), and call it
    // on blocks of targets from the threads of a parallel region, each with its own pair data
    // and operators (local::forEachTarget then loops on the calling thread, untimed).
    virtual bool providesOperators() const { return false; }
    // A matrix correction without a compact form: a solver reads its per-pair weights.
    bool buildsPairWeights() const { return usesMatrices() && !providesOperators(); }
    virtual bool computeOperators(const PairData<1>&, GradientOperators<1>&) const { return false; }
    virtual bool computeOperators(const PairData<2>&, GradientOperators<2>&) const { return false; }
    virtual bool computeOperators(const PairData<3>&, GradientOperators<3>&) const { return false; }

protected:
    // sph::Error unless the per-pair arrays match the neighbour list (and grad W is there when
    // the model needs it) and the mask, if any, has one entry per pair; moments-only pair data
    // (PairData::momentsOnly) serves the compact operators (`operators`) only.
    template <int Dim>
    void checkInput(const PairData<Dim>& p, const PairMask* keep, bool operators = false) const
    {
        checkSizes({p.list != nullptr, p.targets(), p.pairs(), p.x.size(), p.h.size(),
                    p.self.size(), p.dx.size(), p.W.size(), p.gradW.size(), p.V.size(),
                    keep ? keep->size() : p.pairs(), p.moments.empty() ? p.targets() : p.moments.size(),
                    p.momentsOnly, operators && keep == nullptr});
    }
    // The threads' split of the model's loop over targets (ThreadBalance.hpp), learnt from the
    // timing of the previous calls; it changes which thread computes a target, never the result.
    // Hence mutable, and one object's compute calls are not to run concurrently.
    ThreadBalance& targetBalance() const { return targetBalance_; }

private:
    struct Sizes {
        bool hasList;
        std::size_t targets, pairs, x, h, self, dx, W, gradW, V, mask, moments;
        bool momentsOnly, operators;
    };
    void checkSizes(const Sizes& n) const;
    template <int Dim>
    void computeFiltered(const PairData<Dim>& p, const PairMask& keep, Weights<Dim>& w) const;

    std::string type_;
    mutable ThreadBalance targetBalance_;
};

namespace detail {
// Whether Model has computeWeights<Dim>(PairData, Pairs, Weights) (the maskable form).
template <class Model, int Dim, class = void>
struct TakesPairSubset : std::false_type {};
template <class Model, int Dim>
using MaskedComputeWeights = decltype(std::declval<const Model&>().template computeWeights<Dim>(
    std::declval<const PairData<Dim>&>(), std::declval<const MaskedPairs&>(),
    std::declval<Weights<Dim>&>()));
template <class Model, int Dim>
struct TakesPairSubset<Model, Dim, std::void_t<MaskedComputeWeights<Model, Dim>>>
    : std::true_type {};
// Whether Model's computeWeights also fills GradientOperators (the compact gradient form).
template <class Model, int Dim, class = void>
struct FillsOperators : std::false_type {};
template <class Model, int Dim>
using OperatorComputeWeights = decltype(std::declval<const Model&>().template computeWeights<Dim>(
    std::declval<const PairData<Dim>&>(), std::declval<const AllPairs&>(),
    std::declval<GradientOperators<Dim>&>()));
template <class Model, int Dim>
struct FillsOperators<Model, Dim, std::void_t<OperatorComputeWeights<Model, Dim>>>
    : std::true_type {};
} // namespace detail

template <class Model>
class CorrectionOf : public Correction {
public:
    using Correction::Correction;
    void compute(const PairData<1>& p, Weights<1>& w) const override { run(p, w); }
    void compute(const PairData<2>& p, Weights<2>& w) const override { run(p, w); }
    void compute(const PairData<3>& p, Weights<3>& w) const override { run(p, w); }
    void computeMasked(const PairData<1>& p, const PairMask& keep, Weights<1>& w) const override
    {
        runMasked(p, keep, w);
    }
    void computeMasked(const PairData<2>& p, const PairMask& keep, Weights<2>& w) const override
    {
        runMasked(p, keep, w);
    }
    void computeMasked(const PairData<3>& p, const PairMask& keep, Weights<3>& w) const override
    {
        runMasked(p, keep, w);
    }

    bool providesOperators() const override { return detail::FillsOperators<Model, 2>::value; }
    bool computeOperators(const PairData<1>& p, GradientOperators<1>& g) const override { return runOperators(p, g); }
    bool computeOperators(const PairData<2>& p, GradientOperators<2>& g) const override { return runOperators(p, g); }
    bool computeOperators(const PairData<3>& p, GradientOperators<3>& g) const override { return runOperators(p, g); }

private:
    template <int Dim>
    bool runOperators(const PairData<Dim>& p, GradientOperators<Dim>& g) const
    {
        if constexpr (detail::FillsOperators<Model, Dim>::value) {
            checkInput(p, nullptr, true);
            g.resize(p.targets());
            static_cast<const Model&>(*this).template computeWeights<Dim>(p, AllPairs{}, g);
            countFallbacks(g);
            return true;
        } else {
            return false;
        }
    }

    template <int Dim>
    void run(const PairData<Dim>& p, Weights<Dim>& w) const
    {
        checkInput(p, nullptr);
        w.resize(p.targets(), p.pairs());
        const Model& model = static_cast<const Model&>(*this);
        if constexpr (detail::TakesPairSubset<Model, Dim>::value) {
            model.template computeWeights<Dim>(p, AllPairs{}, w);
        } else {
            model.template computeWeights<Dim>(p, w);
        }
        countFallbacks(w);
    }

    template <int Dim>
    void runMasked(const PairData<Dim>& p, const PairMask& keep, Weights<Dim>& w) const
    {
        if constexpr (detail::TakesPairSubset<Model, Dim>::value) {
            checkInput(p, &keep);
            w.resize(p.targets(), p.pairs());
            static_cast<const Model&>(*this).template computeWeights<Dim>(
                p, MaskedPairs{keep.data()}, w);
            countFallbacks(w);
        } else {
            Correction::computeMasked(p, keep, w); // filtered copy, then compute()
        }
    }

    template <class Out>
    static void countFallbacks(Out& w)
    {
        w.fallbacks = 0;
        for (int l : w.level) w.fallbacks += l > 0 ? 1 : 0;
    }
};

} // namespace sph
