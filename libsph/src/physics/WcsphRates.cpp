// WcsphSolver's rates: the momentum pass (pressure force, plain or corrected, in the
// non-conservative, adjoint or reverse form; artificial or Riemann viscosity; laminar viscosity;
// gravity; delta-SPH's density gradient) and the continuity pass (the divergence and the density
// diffusion), each dispatched once a step to a loop specialised on the selected terms.
#include "sph/physics/WcsphSolver.hpp"

#include "physics/WcsphPairViews.hpp"
#include "sph/physics/SurfaceForce.hpp"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace sph {

namespace {

template <class F>
void dispatchBool(bool b, F&& f)
{
    if (b) f(std::true_type{});
    else f(std::false_type{});
}

template <class F>
void dispatchGradient(int mode, F&& f)
{
    if (mode == 2) f(std::integral_constant<int, 2>{});
    else if (mode == 1) f(std::integral_constant<int, 1>{});
    else f(std::integral_constant<int, 0>{});
}

} // namespace

template <int Dim>
void WcsphSolver<Dim>::momentum(std::size_t first, std::size_t count)
{
    const bool gravity = s_.gravity.squaredNorm() > 0;
    const bool walls = s_.wall.size() > 0;
    dispatchBool(settings_.alpha > 0 || settings_.viscosity == WcsphSettings::Viscosity::Riemann, [&](auto A) {
        dispatchBool(settings_.mu > 0, [&](auto L) {
            dispatchBool(walls, [&](auto Wl) {
                dispatchBool(gravity, [&](auto G) {
                    dispatchGradient(gradientMode(settings_.correctDensityGradient), [&](auto C) {
                        dispatchBool(densityGradientTerm(), [&](auto D) {
                            dispatchGradient(gradientMode(settings_.correctPressureGradient), [&](auto P) {
                                momentumPass<decltype(A)::value, decltype(L)::value, decltype(Wl)::value,
                                             decltype(G)::value, decltype(C)::value, decltype(D)::value,
                                             decltype(P)::value>(first, count);
                            });
                        });
                    });
                });
            });
        });
    });
}

template <int Dim>
void WcsphSolver<Dim>::addSurfaceForce()
{
    surface_->addAcceleration(s_, pairs_, corrected_ && !operators_ ? &weights_ : nullptr, *acceleration_);
}

template <int Dim>
void WcsphSolver<Dim>::continuity(std::size_t first, std::size_t count, const Vec<Dim>* v)
{
    const bool diffusion = settings_.diffusion == WcsphSettings::Diffusion::Riemann ||
                           (settings_.diffusion != WcsphSettings::Diffusion::None && settings_.delta > 0);
    const bool walls = s_.wall.size() > 0;
    dispatchBool(diffusion, [&](auto D) {
        dispatchBool(walls, [&](auto Wl) {
            dispatchGradient(gradientMode(settings_.correctDivergence), [&](auto C) {
                continuityPass<decltype(D)::value, decltype(Wl)::value, decltype(C)::value>(first, count, v);
            });
        });
    });
}

// b_ji, the gradient weight of the reverse pair (target j, source i) of pair k = (i, j), j fluid:
// from j's operator and the pair terms seen from j (grad_j W_ji = -grad_i W_ij, d_ji = -d_ij).
template <int Dim>
inline Vec<Dim> WcsphSolver<Dim>::reverseWeight(std::size_t pair, std::size_t i, std::size_t j, Real W,
                                                const Vec<Dim>& gradW, const Vec<Dim>& d) const
{
    if (operators_) {
        const Real Vi = m_[i] / rho_[i];
        return ops_.G[j] * GradientOperators<Dim>::terms(W, Vi, -gradW, -d);
    }
    return weights_.b[std::size_t(reverse_[pair])];
}

template <int Dim>
int WcsphSolver<Dim>::gradientMode(bool correctedTerm) const
{
    if (!corrected_ || !correctedTerm) return Plain;
    return operators_ ? Operators : PairWeights;
}

// The gradient weight of pair q of a target: the correction's b_k, or plain SPH V_j grad_i W_ij.
template <int Dim>
template <int Grad>
inline Vec<Dim> WcsphSolver<Dim>::gradientWeight(const TargetPairs& tp, std::size_t q, Real Vj,
                                                 const Vec<Dim>& gradW) const
{
    if constexpr (Grad == PairWeights) return weights_.b[tp.first + q];
    else return Vj * gradW;
}

template <int Dim>
template <bool Artificial, bool Laminar, bool Walls, bool Gravity, int Grad, bool DensityGradient, int PressureGrad>
void WcsphSolver<Dim>::momentumPass(std::size_t first, std::size_t count)
{
    auto& f = s_.fluid;
    auto& acc = *acceleration_;
    const std::size_t nf = f.size();
    // Raw pointers to the arrays of the pair loop, and each target's TargetPairs: locals, which no
    // store can change, so the compiler keeps them in registers (member vectors are reloaded
    // through `this`).
    const Vec<Dim>* const wallVisc = s_.wall.velocity.data();
    const Vec<Dim>* const x = x_.data();
    const Real* const vol = vol_.data();
    const Real h = h_, eta2 = 0.01 * h_ * h_;
    // The laminar term's guard against r -> 0 only: x.grad W / r^2 = W'(r) / r stays finite for the
    // kernels here. Morris's 0.01 h^2 lowers the viscosity by about 1.5% at h = 2 dx, at every
    // resolution (the Taylor-Green vortex's kinetic energy decayed 2.8% too slowly at t = 1 for
    // dx = 1/50 and 1/100 alike).
    const Real laminarEta2 = 1e-6 * h_ * h_;
    const Real c0 = eos_->c0();
    const bool renormalised = viscosityRenormalised();
    const Real twoMu = 2.0 * settings_.mu;
    const Real alpha = settings_.alpha;
    const bool alphaWalls = settings_.alphaWalls;
    const bool riemann = settings_.viscosity == WcsphSettings::Viscosity::Riemann;
    const Real riemannEta = settings_.eta;
    const Vec<Dim> g = s_.gravity;
    // How the pressure force's gradient is formed, a template parameter as Grad is for the density
    // gradient: the loop carries only that form's sums. (At run time, the unused sums kept the
    // accumulators out of registers: 10% more time in this pass, fpm, dx 0.01, one thread.)
    constexpr bool correctedP = PressureGrad != Plain;
    constexpr bool operatorP = PressureGrad == Operators;
    // The conservative forms (WcsphSolver.hpp): m_i a_i = -sum_j (c_ij V_i b_ij - q_ij V_j b_ji),
    // (c, q) = (p_i, p_j) adjoint, (p_j, p_i) reverse; walls: -(p_i + p_j) V_i b_ij.
    const bool conservativeP = correctedP && settings_.form != WcsphSettings::Form::NonConservative;
    const bool reverseForm = settings_.form == WcsphSettings::Form::Reverse;
    using Ops = GradientOperators<Dim>;
    PairScratch scratch;
    // s += df (W V, V grad W, W V d), the moment part only if an operator reads it.
    const bool moments = momentSums_;
    auto addSums = [moments](typename Ops::Sums& sum, Real df, Real wv, const Vec<Dim>& vgw, const Vec<Dim>& d) {
        sum[0] += df * wv;
        sum.template segment<Dim>(1) += df * vgw;
        if (moments) sum.template tail<Dim>() += (df * wv) * d;
    };

    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Real rhoi = rho_[ii], pi = p_[ii];
        const Real pOverRho2 = pOverRho2_[ii];
        const Vec<Dim> vi = v_[ii], xi = x[ii];
        Vec<Dim> a = Vec<Dim>::Zero(), gradP = Vec<Dim>::Zero(), gradRho = Vec<Dim>::Zero();
        Vec<Dim> fromNeighbours = Vec<Dim>::Zero(); // conservative forms: sum_j q_ij V_j b_ji
        typename Ops::Sums sumRho = Ops::Sums::Zero(), sumP = Ops::Sums::Zero();
        const TargetPairs tp = pairsOf(ii, scratch);
        for (std::size_t kk = 0; kk < tp.count; ++kk) {
            const std::size_t j = std::size_t(tp.j[kk]);
            if (j == ii) continue;
            const Vec<Dim> d = image(x[j] - xi); // x_j - x_i, as the fill formed it
            const Vec<Dim> gw = tp.gradFactor[kk] * d;
            const Real rhoj = rho_[j], mj = m_[j];
            // delta-SPH's renormalised density gradient, sum_j B_ij (rho_j - rho_i).
            if constexpr (DensityGradient) {
                if constexpr (Grad == Operators) addSums(sumRho, rhoj - rhoi, tp.W[kk] * vol[j], vol[j] * gw, d);
                else gradRho += (rhoj - rhoi) * gradientWeight<Grad>(tp, kk, vol[j], gw);
            }
            if (conservativeP) {
                const bool wall = Walls && j >= nf;
                const Real c = wall ? pi + p_[j] : reverseForm ? p_[j] : pi;
                if (operatorP) addSums(sumP, c, tp.W[kk] * vol[j], vol[j] * gw, d);
                else gradP += c * weights_.b[tp.first + kk];
                if (!wall) {
                    fromNeighbours += ((reverseForm ? pi : p_[j]) * vol[j])
                                      * reverseWeight(tp.first + kk, ii, j, tp.W[kk], gw, d);
                }
            } else if (operatorP) addSums(sumP, p_[j] - pi, tp.W[kk] * vol[j], vol[j] * gw, d);
            else if (correctedP) gradP += (p_[j] - pi) * weights_.b[tp.first + kk];
            else a -= (mj * (pOverRho2 + pOverRho2_[j])) * gw;
            if constexpr (Artificial || Laminar) {
                Vec<Dim> vj = v_[j];
                if constexpr (Walls) {
                    if (j >= nf) vj = wallVisc[j - nf];
                }
                const Vec<Dim> vij = vi - vj;
                const Real r2 = d.squaredNorm();
                const Real xv = -vij.dot(d); // x_ij . v_ij
                if constexpr (Artificial) {
                    const bool wallPair = Walls && j >= nf;
                    if (riemann) {
                        // The linearised Riemann solver's p* - (p_i + p_j)/2 = rho_ij beta dU / 2
                        // (Zhang, Hu & Adams 2017), dU = (v_i - v_j) . e_ij > 0 compressing,
                        // e_ij = (x_j - x_i)/r; the limiter beta = min(eta dU, c0) keeps it off
                        // slow, smooth flow. Its pair force (2 p* in the pressure force's place)
                        // is antisymmetric: momentum is conserved, energy dissipated. A wall
                        // moves with the tangential part of the fluid's velocity next to it
                        // (wallSlip_): it damps the approach, not the flow along it.
                        Real dU = -xv;
                        if constexpr (Walls) {
                            if (wallPair) dU = alphaWalls ? (vi - wallSlip_[j - nf]).dot(d) : 0.0;
                        }
                        dU /= std::sqrt(r2);
                        if (dU > 0) {
                            const Real beta = std::min(riemannEta * dU, c0);
                            a -= (mj * 0.5 * (rhoi + rhoj) * beta * dU / (rhoi * rhoj)) * gw;
                        }
                    } else if (xv < 0 && (alphaWalls || !wallPair)) {
                        // Monaghan (1992), approaching pairs only (and fluid pairs only with walls
                        // no): Pi_ij = -alpha c0 mu_ij / rho_ij, mu_ij = h x.v / (r^2 + eta^2), one
                        // division (two in a row held the pass up).
                        const Real piij = -alpha * c0 * h * xv / ((r2 + eta2) * (0.5 * (rhoi + rhoj)));
                        a -= (mj * piij) * gw;
                    }
                }
                if constexpr (Laminar) {
                    // Morris et al. (1997): sum_j m_j (mu_i + mu_j)/(rho_i rho_j) x_ij.gradW/(r^2 + eta^2) v_ij,
                    // renormalised (correctedTerms viscosity) by the pair's mean of the scales
                    // s_i = Dim / sum_j V_j d_ij . grad W_ij (walls: s_i), which keeps it antisymmetric.
                    Real scale = 1.0;
                    if (renormalised) scale = Walls && j >= nf ? viscousScale_[ii] : 0.5 * (viscousScale_[ii] + viscousScale_[j]);
                    a += (scale * mj * twoMu * (-d.dot(gw)) / (rhoi * rhoj * (r2 + laminarEta2))) * vij;
                }
            }
        }
        if (operatorP) gradP = ops_.G[ii] * sumP;
        if (correctedP) a -= gradP / rhoi;
        if (conservativeP) a += fromNeighbours / m_[ii];
        if constexpr (Gravity) a += g;
        acc[ii] = a;
        if constexpr (DensityGradient) {
            if constexpr (Grad == Operators) gradRho = ops_.G[ii] * sumRho;
            gradRho_[ii] = gradRho;
        }
    }
}

template <int Dim>
template <bool Diffusion, bool Walls, int Grad>
void WcsphSolver<Dim>::continuityPass(std::size_t first, std::size_t count, const Vec<Dim>* v)
{
    auto& f = s_.fluid;
    auto& drhoOut = *densityRate_;
    const std::size_t nf = f.size();
    // Locals, as in momentumPass (delta-SPH's density gradient; the pairs through TargetPairs).
    const Vec<Dim>* const gradRho = gradRho_.data();
    const Vec<Dim>* const x = x_.data();
    const Real* const vol = vol_.data();
    const Real eta2 = 0.01 * h_ * h_;
    const Real diffusionCoefficient = settings_.delta * h_ * eos_->c0();
    const bool deltaSph = settings_.diffusion == WcsphSettings::Diffusion::DeltaSph;
    const bool riemann = settings_.diffusion == WcsphSettings::Diffusion::Riemann;
    const Real c0 = eos_->c0();
    using Ops = GradientOperators<Dim>;
    using SumsOfVelocity = Eigen::Matrix<Real, Ops::columns, Dim>;
    PairScratch scratch;
    // The reverse form's divergence, -sum_j (V_j / V_i) b_ji . (v_j - v_i), the neighbour's
    // operator (walls: b_ij, their mirror).
    const bool reverse = Grad != Plain && settings_.form == WcsphSettings::Form::Reverse;

    for (std::size_t ii = first; ii < first + count; ++ii) {
        const Real rhoi = rho_[ii];
        const Real Vi = vol_[ii];
        const Vec<Dim> vi = v[ii], xi = x[ii];
        Real divV = 0.0, diffusion = 0.0;
        SumsOfVelocity sumV = SumsOfVelocity::Zero(); // operators: the pair sums of each v component
        const TargetPairs tp = pairsOf(ii, scratch);
        for (std::size_t kk = 0; kk < tp.count; ++kk) {
            const std::size_t j = std::size_t(tp.j[kk]);
            if (j == ii) continue;
            const Vec<Dim> d = image(x[j] - xi); // x_j - x_i, as the fill formed it
            const Vec<Dim> gw = tp.gradFactor[kk] * d;
            const Real Vj = vol[j];
            Vec<Dim> vj = v[j];
            if constexpr (Walls && Grad != Plain) {
                if (j >= nf) vj = wallSlip_[j - nf];
            }
            if (reverse && (!Walls || j < nf)) {
                divV -= (Vj / Vi) * reverseWeight(tp.first + kk, ii, j, tp.W[kk], gw, d).dot(vj - vi);
            } else if constexpr (Grad == Operators) {
                const Vec<Dim> dv = vj - vi;
                const Real wv = tp.W[kk] * Vj;
                sumV.row(0) += wv * dv.transpose();
                sumV.template middleRows<Dim>(1).noalias() += (Vj * gw) * dv.transpose();
                if (momentSums_) sumV.template bottomRows<Dim>().noalias() += (wv * d) * dv.transpose();
            } else {
                divV += gradientWeight<Grad>(tp, kk, Vj, gw).dot(vj - vi);
            }
            if constexpr (Diffusion) {
                if (riemann) {
                    // The Riemann solver's u* - (u_L + u_R)/2 = (p_L - p_R) / (2 rho_ij c0) along
                    // e_ij in the continuity equation 2 rho_i sum_j V_j (v_i - v*) . grad W:
                    // -rho_i/(rho_ij c0) sum_j V_j (p_i - p_j) e_ij . grad W_ij, a pressure
                    // diffusion (e_ij . grad W_ij = d . grad W / r >= 0). With the walls too:
                    // their extrapolated pressure carries the hydrostatic gradient, so a particle
                    // at rest on the floor sees no difference to diffuse (fluid pairs alone took
                    // one next to the floor below 0.7 rho0 at a surge front, dx 0.01).
                    const Real eGradW = d.dot(gw) / std::sqrt(d.squaredNorm());
                    diffusion -= Vj * (p_[ii] - p_[j]) * eGradW / (0.5 * (rhoi + rho_[j]) * c0);
                } else if (!Walls || j < nf) { // density diffusion between fluid particles only
                    Vec<Dim> psi = (2.0 * (rho_[j] - rhoi) / (d.squaredNorm() + eta2)) * d;
                    if (deltaSph) psi -= gradRho[ii] + gradRho[j];
                    diffusion += Vj * psi.dot(gw);
                }
            }
        }
        if constexpr (Grad == Operators) divV += (ops_.G[ii] * sumV).trace(); // sum_a d v_a / d x_a
        drhoOut[ii] = -rhoi * divV + (Diffusion ? (riemann ? rhoi * diffusion : diffusionCoefficient * diffusion) : 0.0);
    }
}

// The entry points for the dimensions that WcsphSolver.cpp instantiates.
template void WcsphSolver<1>::momentum(std::size_t, std::size_t);
template void WcsphSolver<2>::momentum(std::size_t, std::size_t);
template void WcsphSolver<3>::momentum(std::size_t, std::size_t);
template void WcsphSolver<1>::addSurfaceForce();
template void WcsphSolver<2>::addSurfaceForce();
template void WcsphSolver<3>::addSurfaceForce();
template void WcsphSolver<1>::continuity(std::size_t, std::size_t, const Vec<1>*);
template void WcsphSolver<2>::continuity(std::size_t, std::size_t, const Vec<2>*);
template void WcsphSolver<3>::continuity(std::size_t, std::size_t, const Vec<3>*);

} // namespace sph
