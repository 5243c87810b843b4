#pragma once
// Smoothing kernels W(r, h) = alpha_d w(r/h) / h^dim with compact support (methods.md §1).
// Selected at run time from `kernel { type cubicSpline; hOverDx 1.3; }` in system/sphSchemes.
// Hot loops never call a kernel per pair through a virtual function: they call evaluate() once for
// a whole pair list (one virtual call, an inlined loop inside).
#include "sph/core/Dictionary.hpp"
#include "sph/core/Export.hpp"
#include "sph/core/Registry.hpp"
#include "sph/core/Types.hpp"

#include <cmath>
#include <memory>
#include <vector>

namespace sph {

class SPH_EXPORT Kernel {
public:
    using Registry = sph::Registry<Kernel, const Dictionary&, int>;
    static Registry& registry();
    // Builds the kernel named by dict's `type` for `dim` dimensions; unknown types and keys are
    // errors naming the file and line.
    static std::unique_ptr<Kernel> New(const Dictionary& dict, int dim);

    // Reads hOverDx (default 1.3): the smoothing length in units of the particle spacing.
    Kernel(const Dictionary& dict, int dim);
    virtual ~Kernel() = default;

    int dim() const { return dim_; }
    Real hOverDx() const { return hOverDx_; }

    virtual Real support() const = 0;   // support radius in units of h (W = 0 for r >= support h)
    virtual Real w(Real q) const = 0;   // alpha_d w(q): W(r, h) = w(r/h) / h^dim
    virtual Real dwdq(Real q) const = 0;

    // Same arithmetic as evaluate() (q = r * (1/h), 1/h^dim by products), so that a pair
    // evaluated alone or in a batch gives the same bits. The cut is also tested on r itself:
    // r * (1/h) can round to just below the support for r = radius(h), and a pair the neighbour
    // search drops (r >= radius(h)) must weigh exactly 0.
    Real W(Real r, Real h) const
    {
        if (!(r < radius(h))) return 0.0;
        const Real invH = 1.0 / h;
        return w(r * invH) * invHPow(invH);
    }
    Real dWdr(Real r, Real h) const
    {
        if (!(r < radius(h))) return 0.0;
        const Real invH = 1.0 / h;
        return dwdq(r * invH) * invHPow(invH) * invH;
    }
    Real radius(Real h) const { return support() * h; }

    // W and dW/dr for n pairs at distances r[k] with smoothing lengths h[k]; W or dWdr may be null.
    virtual void evaluate(std::size_t n, const Real* r, const Real* h, Real* W, Real* dWdr) const = 0;
    // The same for one smoothing length h for all pairs (the flow solvers): the same bits, without
    // the per-pair division. This default goes through evaluate(); KernelOf hoists 1/h.
    virtual void evaluateUniform(std::size_t n, const Real* r, Real h, Real* W, Real* dWdr) const
    {
        const std::vector<Real> hs(n, h);
        evaluate(n, r, hs.data(), W, dWdr);
    }

    // For the normalisation constants (C++17 has no std::numbers::pi).
    static constexpr Real pi = 3.14159265358979323846;

protected:
    // (1/h)^dim by repeated multiplication: cheaper than std::pow and shared by W() and evaluate().
    Real invHPow(Real invH) const
    {
        Real p = invH;
        for (int i = 1; i < dim_; ++i) p *= invH;
        return p;
    }

private:
    int dim_;
    Real hOverDx_;
};

// Implements Kernel from a shape with static members:
//   static constexpr Real support;          // in units of h
//   static Real alpha(int dim);             // normalisation (times h^dim)
//   static Real w(Real q, int dim);         // shape (may depend on dim: Wendland's 1D forms)
//   static Real dwdq(Real q, int dim);      // d w / d q
template <class Shape>
class KernelOf : public Kernel {
public:
    KernelOf(const Dictionary& dict, int dim) : Kernel(dict, dim), alpha_(Shape::alpha(dim)) {}

    Real support() const override { return Shape::support; }
    Real w(Real q) const override { return q < Shape::support ? alpha_ * Shape::w(q, dim()) : 0.0; }
    Real dwdq(Real q) const override
    {
        return q < Shape::support ? alpha_ * Shape::dwdq(q, dim()) : 0.0;
    }
    void evaluate(std::size_t n, const Real* r, const Real* h, Real* W, Real* dWdr) const override
    {
        const int d = dim();
        for (std::size_t k = 0; k < n; ++k) {
            const Real invH = 1.0 / h[k];
            evaluatePair(k, r, invH, invHPow(invH), Shape::support * h[k], d, W, dWdr);
        }
    }
    void evaluateUniform(std::size_t n, const Real* r, Real h, Real* W, Real* dWdr) const override
    {
        const int d = dim();
        const Real invH = 1.0 / h, invHd = invHPow(invH), cut = Shape::support * h;
        if (!W || !dWdr) {
            for (std::size_t k = 0; k < n; ++k) evaluatePair(k, r, invH, invHd, cut, d, W, dWdr);
            return;
        }
        // Both, the flow solvers' call: one loop without branches, which the compiler vectorises
        // (the shapes' pieces are selects; locals and restrict pointers, so that no store can
        // change alpha_ or r). The arithmetic is evaluatePair's, to the bit.
        const Real alpha = alpha_;
        const Real* __restrict rr = r;
        Real* __restrict w = W;
        Real* __restrict dw = dWdr;
        for (std::size_t k = 0; k < n; ++k) {
            const Real q = rr[k] * invH;
            const bool inside = (rr[k] < cut) & (q < Shape::support);
            const Real wq = alpha * Shape::w(q, d) * invHd;
            const Real dq = alpha * Shape::dwdq(q, d) * invHd * invH;
            w[k] = inside ? wq : 0.0;
            dw[k] = inside ? dq : 0.0;
        }
    }

private:
    // Pair k from 1/h, (1/h)^dim and the support radius: the arithmetic of W() and dWdr().
    void evaluatePair(std::size_t k, const Real* r, Real invH, Real invHd, Real cut, int d, Real* W,
                      Real* dWdr) const
    {
        const Real q = r[k] * invH;
        const bool inside = r[k] < cut && q < Shape::support; // as W()
        if (W) W[k] = inside ? alpha_ * Shape::w(q, d) * invHd : 0.0;
        if (dWdr) dWdr[k] = inside ? alpha_ * Shape::dwdq(q, d) * invHd * invH : 0.0;
    }

    Real alpha_;
};

} // namespace sph
