// ridgeFpm (see MyCorrection.hpp): FPM's system solved as Tikhonov-regularised normal equations,
// with iterated-Tikhonov refinement, and the fallback chain ridgeFpm -> CSPM -> none. A plugin
// may use libsph's installed headers only, so the small dense algebra (Eigen) and the CSPM and
// SPH fallbacks are written out here. The last line is the registration that makes the model
// selectable as `correction { type ridgeFpm; }` once the case loads this library.
#include "MyCorrection.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace my {

using sph::Index;
using sph::Real;

namespace {

template <int Dim>
using VecP = Eigen::Matrix<Real, Dim + 1, 1>;
template <int Dim>
using MatP = Eigen::Matrix<Real, Dim + 1, Dim + 1>;

// Below this the regularised normal matrix is numerically singular: the LDLT solve would have
// fewer than about 4 significant digits left (it needs lambda <~ 1e-12 to happen).
constexpr Real minNormalRcond = 1e-12;
// CSPM fallback: the diagonal normalisation's largest accepted condition number (libsph's
// default maxConditionNumber of `cspm`).
constexpr Real cspmMaxCondition = 1e4;
// Below about a thousand targets waking the thread team costs more than the loop (as libsph).
constexpr Index parallelThreshold = 1024;

// The pair range [first, last) of target i and its self pair.
struct Span {
    std::size_t first, last, self;
};
template <int Dim>
Span spanOf(const sph::PairData<Dim>& p, std::size_t i)
{
    return {std::size_t(p.list->offsets[i]), std::size_t(p.list->offsets[i + 1]),
            std::size_t(p.self[i])};
}

// 1-norm (largest column sum of absolute values).
template <class Matrix>
Real norm1(const Matrix& m)
{
    return m.cwiseAbs().colwise().sum().maxCoeff();
}

// Traditional SPH, a = W V, b = grad W V (zero for cut pairs). Never fails.
template <int Dim, class Pairs>
void sphWeights(const sph::PairData<Dim>& p, std::size_t i, const Pairs& pairs,
                sph::Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    for (std::size_t k = s.first; k < s.last; ++k) {
        const bool in = pairs(Index(k));
        w.a[k] = in ? p.W[k] * p.V[k] : 0.0;
        w.b[k] = in ? sph::Vec<Dim>(p.V[k] * p.gradW[k]) : sph::Vec<Dim>::Zero();
    }
}

// CSPM (Chen & Beraun 1999): Shepard values and the diagonally normalised difference-form
// gradient b^alpha_j = dW^alpha_j V_j / sum_k d^alpha_k dW^alpha_k V_k, the self pair taking
// -sum_j b_j. False, writing nothing, if fewer than Dim + 1 pairs have W V > 0 or the
// non-dimensional diagonal diag(sum W V, m_1 .. m_Dim) has a condition number above 1e4.
template <int Dim, class Pairs>
bool cspmWeights(const sph::PairData<Dim>& p, std::size_t i, const Pairs& pairs,
                 sph::Weights<Dim>& w)
{
    const Span s = spanOf(p, i);
    Real sum = 0.0;
    sph::Vec<Dim> m = sph::Vec<Dim>::Zero(); // sum_j d^alpha dW^alpha V_j (dimensionless, >= 0)
    int count = 0;
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!pairs(Index(k))) continue;
        const Real wv = p.W[k] * p.V[k];
        sum += wv;
        count += wv > 0.0 ? 1 : 0;
        m += (p.V[k] * p.gradW[k]).cwiseProduct(p.dx[k]);
    }
    if (count < Dim + 1) return false;
    const Real largest = std::max(sum, m.maxCoeff());
    const Real smallest = std::min(sum, m.minCoeff());
    if (!(smallest > 0.0 && smallest * cspmMaxCondition >= largest)) return false;

    const sph::Vec<Dim> scale = m.cwiseInverse();
    sph::Vec<Dim> total = sph::Vec<Dim>::Zero();
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!pairs(Index(k))) {
            w.a[k] = 0.0;
            w.b[k].setZero();
            continue;
        }
        w.a[k] = p.W[k] * p.V[k] / sum;
        w.b[k] = (p.V[k] * p.gradW[k]).cwiseProduct(scale); // zero for the self pair
        total += w.b[k];
    }
    w.b[s.self] -= total;
    return true;
}

} // namespace

RidgeFpm::RidgeFpm(const sph::Dictionary& dict)
    : CorrectionOf(dict), lambda_(dict.getOrDefault<Real>("lambda", 1e-10)),
      refinements_(dict.getOrDefault<int>("refinements", 1)),
      consistencyTolerance_(dict.getOrDefault<Real>("consistencyTolerance", 1e-8))
{
    if (!(lambda_ >= 0.0 && std::isfinite(lambda_))) { // also rejects NaN
        std::ostringstream msg;
        msg << "lambda " << lambda_ << " must be >= 0: the ridge parameter added to the"
            << " non-dimensional normal matrix A^T A (default 1e-10)";
        dict.error("lambda", msg.str());
    }
    if (refinements_ < 0 || refinements_ > 10) {
        dict.error("refinements", "refinements " + std::to_string(refinements_)
                                      + " must be 0 ... 10: the iterated-Tikhonov steps after"
                                        " the ridge solve (default 1; 0 is plain ridge)");
    }
    if (!(consistencyTolerance_ > 0.0)) {
        std::ostringstream msg;
        msg << "consistencyTolerance " << consistencyTolerance_
            << " must be > 0: the largest reproduction defect |C A - I|_1 reported as level 0"
            << " (default 1e-8)";
        dict.error("consistencyTolerance", msg.str());
    }
}

template <int Dim, class Pairs>
int RidgeFpm::ridgeWeights(const sph::PairData<Dim>& p, std::size_t i, const Pairs& pairs,
                           sph::Weights<Dim>& w) const
{
    const Span s = spanOf(p, i);
    const Real h = p.h[i];
    const Real invH = 1.0 / h;
    // Test functions (rows) W V and h grad W V, basis (columns) 1 and d / h: all O(1).
    auto psiOf = [&](std::size_t k) {
        VecP<Dim> psi;
        psi[0] = p.W[k] * p.V[k];
        psi.template tail<Dim>() = (h * p.V[k]) * p.gradW[k];
        return psi;
    };
    MatP<Dim> A = MatP<Dim>::Zero();
    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!pairs(Index(k))) continue;
        VecP<Dim> basis;
        basis[0] = 1.0;
        basis.template tail<Dim>() = p.dx[k] * invH;
        A.noalias() += psiOf(k) * basis.transpose();
    }
    if (!A.allFinite()) return -1;

    // N = A^T A + lambda I is symmetric positive definite for lambda > 0 (semi-definite for 0).
    const MatP<Dim> N = A.transpose() * A + lambda_ * MatP<Dim>::Identity();
    const Eigen::LDLT<MatP<Dim>> ldlt(N);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().array() > 0.0).all()) return -1;
    const MatP<Dim> Ninv = ldlt.solve(MatP<Dim>::Identity());
    // rcond = 1 / (|N|_1 |N^-1|_1); false for an infinite or NaN inverse too.
    if (!(norm1(N) * norm1(Ninv) * minNormalRcond <= 1.0)) return -1;

    // C0 = N^-1 A^T (ridge); C_{m+1} = C_m + C0 (I - A C_m) (iterated Tikhonov).
    const MatP<Dim> C0 = Ninv * A.transpose();
    MatP<Dim> C = C0;
    for (int m = 0; m < refinements_; ++m) {
        const MatP<Dim> residual = MatP<Dim>::Identity() - A * C;
        C += C0 * residual;
    }
    // A linear field's exact (f_i, h grad f_i) is y with A y = b, so C b - y = (C A - I) y.
    const Real defect = norm1(C * A - MatP<Dim>::Identity());
    if (!std::isfinite(defect)) return -1;

    for (std::size_t k = s.first; k < s.last; ++k) {
        if (!pairs(Index(k))) {
            w.a[k] = 0.0;
            w.b[k].setZero();
            continue;
        }
        const VecP<Dim> c = C * psiOf(k);
        w.a[k] = c[0];
        w.b[k] = c.template tail<Dim>() * invH;
    }
    return defect <= consistencyTolerance_ ? 0 : 1;
}

template <int Dim, class Pairs>
void RidgeFpm::computeWeights(const sph::PairData<Dim>& p, const Pairs& pairs,
                              sph::Weights<Dim>& w) const
{
    // OpenMP over the targets, each thread a block sized by the base class's ThreadBalance
    // (<sph/core/ThreadBalance.hpp>) from the previous call's timings: equal blocks leave a
    // thread waiting when the cost varies along the particles or the CPUs differ in speed.
    const std::size_t n = p.targets();
    targetBalance().run(n, Index(n) >= parallelThreshold, [&](std::size_t first, std::size_t count) {
        for (std::size_t i = first; i < first + count; ++i) {
            const int level = ridgeWeights(p, i, pairs, w);
            if (level >= 0) {
                w.level[i] = level;
            } else if (cspmWeights(p, i, pairs, w)) {
                w.level[i] = 2;
            } else {
                w.level[i] = 3;
                sphWeights(p, i, pairs, w);
            }
        }
    });
}

} // namespace my

namespace {
const sph::Register<sph::Correction, my::RidgeFpm> reg{
    "ridgeFpm", "FPM with Tikhonov (ridge) regularisation (myCorrection plugin)"};
} // namespace
