#pragma once
// Per-particle building blocks of the corrections (methods.md §2, methods-reference.md §1.1-1.5).
// Each function fills the weights of ONE target i (its pair range of Weights::a and ::b) and
// returns false, writing nothing, if i's neighbourhood is degenerate for that method; the models
// chain them (fpm -> cspm -> none, ...). `keep(k)` restricts the sums to a subset of i's pairs
// (the discontinuity cut): weights of left-out pairs are 0. Nothing here allocates.
//
// Non-dimensionalisation (methods-reference §1.4 conditioning tip): with h = h_i, every matrix is
// built from the O(1) quantities W V, h grad W V and d_ij / h, i.e. for the unknowns
// (f_i, h grad f_i); the gradient weights are divided by h at the end.
//
// Degeneracy test (the same for every method): i's neighbourhood is degenerate if
//   - fewer than Dim + 1 pairs (the self pair included) in the subset have W V > 0: a linear
//     field has Dim + 1 coefficients, fewer points cannot determine it; or
//   - the reciprocal condition number of the non-dimensional matrix is below minRcond =
//     1 / maxConditionNumber. It is computed exactly in the 1-norm, rcond = 1/(|A|_1 |A^-1|_1),
//     from the inverse that the weights need anyway (cheaper and sharper than an estimate for
//     these 2x2 ... 4x4 matrices); a decomposition with an exactly zero pivot is rejected before
//     anything is divided by it. For the diagonal (CSPM-type) normalisations the matrix is
//     diag(sum W V, m_1 .. m_Dim) and rcond = min/max of the diagonal.
// The condition number bounds how much the weights amplify noise in f (|sum_j b_j| ~ cond / h),
// which is what destabilises a flow solver long before round-off (cond * 1e-16) matters.
#include "sph/core/Dictionary.hpp"
#include "sph/corrections/PairData.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <sstream>

namespace sph::local {

template <int Dim>
using VecP = Eigen::Matrix<Real, Dim + 1, 1>;
template <int Dim>
using MatP = Eigen::Matrix<Real, Dim + 1, Dim + 1>;

// Default of `maxConditionNumber`. Measured 1-norm condition numbers of legitimate
// neighbourhoods (cubic spline, h = 1.0-1.5 dx): 1-6 inside jittered blocks, up to ~30 at the
// corners of a jittered 3D block and at one-sided (cut) supports in the paper's 1D cases and in
// 2D. 1e4 leaves a margin of ~300 over those, lies in the range used in practice
// (methods-reference §1.8: 1e3-1e4) and keeps the noise amplification of the weights bounded;
// a nearly degenerate splash particle (cond 1e5 ... 1e16) falls back instead of producing
// gradients dominated by the noise of its few neighbours.
constexpr Real defaultMaxConditionNumber = 1e4;

// Reads `maxConditionNumber` (> 1) and returns its reciprocal, the smallest accepted rcond.
inline Real readMinRcond(const Dictionary& dict)
{
    const Real maxCond = dict.getOrDefault<Real>("maxConditionNumber", defaultMaxConditionNumber);
    if (!(maxCond > 1.0)) { // also rejects NaN
        std::ostringstream msg;
        msg << "maxConditionNumber " << maxCond
            << " must be larger than 1: it is the largest accepted condition number of a"
               " particle's correction matrix (default "
            << defaultMaxConditionNumber << ")";
        dict.error("maxConditionNumber", msg.str());
    }
    return 1.0 / maxCond;
}

// Below a few thousand targets waking the thread team costs more than the loop.
constexpr Index parallelThreshold = 4096;

// body(i) for every target, OpenMP over targets (each writes only its own pair range).
template <int Dim, class Body>
void forEachTarget(const PairData<Dim>& p, const Body& body)
{
    const Index n = Index(p.targets());
#pragma omp parallel for schedule(static) if (n >= parallelThreshold)
    for (Index i = 0; i < n; ++i) body(std::size_t(i));
}

// The pairs of target i: [first, last), and the self pair.
struct Span {
    std::size_t first, last, self;
};
template <int Dim>
Span spanOf(const PairData<Dim>& p, std::size_t i)
{
    return {std::size_t(p.list->offsets[i]), std::size_t(p.list->offsets[i + 1]),
            std::size_t(p.self[i])};
}

// Test functions psi^alpha of the gradient equations, non-dimensional (times V_j):
// FPM and CSPM use the kernel gradient, h grad_i W_ij V_j ...
struct KernelGradientTest {
    static constexpr bool symmetric = false;
    template <int Dim>
    static Vec<Dim> psi(const PairData<Dim>& p, std::size_t k, Real h)
    {
        return (h * p.V[k]) * p.gradW[k];
    }
};
// ... KGF and its diagonal form the first moments, (d_ij / h) W_ij V_j (no kernel derivative).
struct KernelMomentTest {
    static constexpr bool symmetric = true;
    template <int Dim>
    static Vec<Dim> psi(const PairData<Dim>& p, std::size_t k, Real h)
    {
        return (p.W[k] * p.V[k] / h) * p.dx[k];
    }
};

// Inverse of a small non-dimensional matrix if it is regular and rcond >= minRcond.
template <class Matrix>
bool regular(const Eigen::PartialPivLU<Matrix>& lu)
{
    return (lu.matrixLU().diagonal().array() != 0.0).all();
}
template <class Matrix>
bool regular(const Eigen::LDLT<Matrix>& ldlt)
{
    return ldlt.info() == Eigen::Success && (ldlt.vectorD().array() != 0.0).all();
}
template <class Decomposition, class Matrix>
bool invertWellConditioned(const Matrix& A, Real minRcond, Matrix& inverse)
{
    const Decomposition dec(A);
    if (!regular(dec)) return false;
    inverse = dec.solve(Matrix::Identity());
    const Real normA = A.cwiseAbs().colwise().sum().maxCoeff();
    const Real normInverse = inverse.cwiseAbs().colwise().sum().maxCoeff();
    // rcond = 1 / (normA normInverse) >= minRcond; false for an infinite or NaN inverse.
    return normA * normInverse * minRcond <= 1.0;
}

// Traditional SPH: a = W V, b = grad_i W V (zero when the pair data carries no kernel gradient:
// the last fallback of KGF, which must not need one). Never fails.
template <int Dim, class Keep>
void sphWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    const bool hasGradient = !p.gradW.empty();
    for (std::size_t k = s.first; k < s.last; ++k) {
        const bool in = keep(Index(k));
        w.a[k] = in ? p.W[k] * p.V[k] : 0.0;
        w.b[k] = in && hasGradient ? Vec<Dim>(p.V[k] * p.gradW[k]) : Vec<Dim>::Zero();
    }
}

// Shepard values a = W V / sum W V and a diagonally normalised difference-form gradient
// b^alpha_j = psi^alpha_j / sum_k psi^alpha_k d^alpha_k (cross terms dropped), the self pair
// taking -sum_j b_j. Test = KernelGradientTest: CSPM (Chen & Beraun 1999); KernelMomentTest: the
// same simplification of the KGF system (what CSPM is to FPM), used as KGF's first fallback.
template <class Test, int Dim, class Keep>
bool diagonalWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                     Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    const Real h = p.h[i];
    const Real invH = 1.0 / h;
    Real sum = 0.0;
    Vec<Dim> m = Vec<Dim>::Zero();
    int count = 0;
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) continue;
        const Real wv = p.W[k] * p.V[k];
        sum += wv;
        count += wv > 0.0 ? 1 : 0;
        m += Test::psi(p, k, h).cwiseProduct(p.dx[k] * invH); // psi^alpha d^alpha >= 0
    }
    if (count < Dim + 1) return false;
    const Real largest = std::max(sum, m.maxCoeff());
    const Real smallest = std::min(sum, m.minCoeff());
    if (!(smallest > 0.0 && smallest >= minRcond * largest)) return false;

    const Real invSum = 1.0 / sum;
    const Vec<Dim> scale = (m * h).cwiseInverse(); // gradient weights back in 1/length
    Vec<Dim> total = Vec<Dim>::Zero();
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) {
            w.a[k] = 0.0;
            w.b[k].setZero();
            continue;
        }
        w.a[k] = p.W[k] * p.V[k] * invSum;
        w.b[k] = Test::psi(p, k, h).cwiseProduct(scale); // zero for the self pair
        total += w.b[k];
    }
    w.b[s.self] -= total; // sum_j (f_j - f_i) b_j
    return true;
}

template <int Dim, class Keep>
bool cspmWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                 Weights<Dim>& w)
{
    return diagonalWeights<KernelGradientTest>(p, i, keep, minRcond, w);
}

template <int Dim, class Keep>
bool kgfDiagonalWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                        Weights<Dim>& w)
{
    return diagonalWeights<KernelMomentTest>(p, i, keep, minRcond, w);
}

// Bonet & Lok (1999) gradient correction with Shepard values:
//   b_j = L_i grad_i W_ij V_j (self pair -sum), L_i = M_i^-1, M_i = sum_j V_j grad_i W_ij (x) d_ij,
// i.e. M(alpha, beta) = sum_j V_j dW/dx_alpha d_ij^beta (dimensionless as it stands). Then
// sum_j (f_j - f_i) b_j = L M grad f = grad f for a linear f; M^T instead would be wrong.
template <int Dim, class Keep>
bool kernelGradientCorrectionWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep,
                                     Real minRcond, Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    Real sum = 0.0;
    Mat<Dim> M = Mat<Dim>::Zero();
    int count = 0;
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) continue;
        const Real wv = p.W[k] * p.V[k];
        sum += wv;
        count += wv > 0.0 ? 1 : 0;
        M.noalias() += (p.V[k] * p.gradW[k]) * p.dx[k].transpose();
    }
    if (count < Dim + 1) return false;
    Mat<Dim> L;
    if (!invertWellConditioned<Eigen::PartialPivLU<Mat<Dim>>>(M, minRcond, L)) return false;

    const Real invSum = 1.0 / sum;
    Vec<Dim> total = Vec<Dim>::Zero();
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) {
            w.a[k] = 0.0;
            w.b[k].setZero();
            continue;
        }
        w.a[k] = p.W[k] * p.V[k] * invSum;
        w.b[k].noalias() = L * (p.V[k] * p.gradW[k]);
        total += w.b[k];
    }
    w.b[s.self] -= total;
    return true;
}

// The full first-order system (FPM with KernelGradientTest and LU; KGF with KernelMomentTest
// and LDLT): rows are the test functions psi~ = (W V, psi~^alpha), columns the linear basis
// (1, d_ij / h); A~ (f_i, h grad f_i) = sum_j psi~_j f_j, so (a_j, h b_j) = A~^-1 psi~_j.
// No difference form: the self pair enters through psi~ like every other pair.
template <class Test, template <class> class Decomposition, int Dim, class Keep>
bool linearSystemWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                         Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    const Real h = p.h[i];
    const Real invH = 1.0 / h;
    auto psiOf = [&](std::size_t k) {
        VecP<Dim> psi;
        psi[0] = p.W[k] * p.V[k];
        psi.template tail<Dim>() = Test::psi(p, k, h);
        return psi;
    };
    MatP<Dim> A = MatP<Dim>::Zero();
    int count = 0;
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) continue;
        const Real wv = p.W[k] * p.V[k];
        count += wv > 0.0 ? 1 : 0;
        VecP<Dim> basis;
        basis[0] = 1.0;
        basis.template tail<Dim>() = p.dx[k] * invH;
        if constexpr (Test::symmetric) {
            A.noalias() += wv * (basis * basis.transpose()); // exactly symmetric
        } else {
            A.noalias() += psiOf(k) * basis.transpose();
        }
    }
    if (count < Dim + 1) return false;
    MatP<Dim> inverse;
    if (!invertWellConditioned<Decomposition<MatP<Dim>>>(A, minRcond, inverse)) return false;

    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!keep(Index(k))) {
            w.a[k] = 0.0;
            w.b[k].setZero();
            continue;
        }
        const VecP<Dim> c = inverse * psiOf(k);
        w.a[k] = c[0];
        w.b[k] = c.template tail<Dim>() * invH;
    }
    return true;
}

template <class Matrix>
using PartialPivLU = Eigen::PartialPivLU<Matrix>;
template <class Matrix>
using LDLT = Eigen::LDLT<Matrix>;

template <int Dim, class Keep>
bool fpmWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                Weights<Dim>& w)
{
    return linearSystemWeights<KernelGradientTest, PartialPivLU>(p, i, keep, minRcond, w);
}

template <int Dim, class Keep>
bool kgfWeights(const PairData<Dim>& p, std::size_t i, const Keep& keep, Real minRcond,
                Weights<Dim>& w)
{
    return linearSystemWeights<KernelMomentTest, LDLT>(p, i, keep, minRcond, w);
}

} // namespace sph::local
