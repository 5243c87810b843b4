#pragma once
// Curvature of a free surface from the positions of its particles (csf `curvature surfaceFit`).
//
// At a free-surface particle i, with the unit normal n^_i (pointing into the liquid) and
// tangent coordinates s = (x_j - x_i) . t (t orthonormal to n^_i), the surface particles j of
// i's support give heights y_j = (x_j - x_i) . n^_i. A kernel-weighted least-squares fit of
// the quadric y(s) = a + b . s + s^T C s (i itself included, weights W_ij, coordinates scaled
// by h) is a quadratic moving-least-squares approximation of the surface: it reproduces any
// quadratic surface exactly. The curvature of the fitted graph at s = 0,
//     2D: kappa = 2 c / (1 + b^2)^(3/2)
//     3D: kappa = 2 [(1 + b2^2) c11 - b1 b2 c12 + (1 + b1^2) c22] / (1 + |b|^2)^(3/2)
// (the sum of the principal curvatures), is positive where the surface is convex.
//
// Why not only -div n^: the normal is a kernel average of the colour, and a particle pushed
// out of the surface lowers the colour around it, which the divergence reads as a dent
// (negative curvature). The resulting force pushes the particle further out: on the square
// droplet the surface grew spikes of about 4 h and the drop blew up within a few ms. The fit sees
// the same particle as a bump, and its force pulls the particle back.
#include "sph/core/Types.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <cstddef>

namespace sph {

// Accumulates one fit: add() each surface neighbour (and i itself at d = 0), then curvature().
template <int Dim>
class SurfaceFit {
public:
    static constexpr int terms = 1 + (Dim - 1) + (Dim - 1) * Dim / 2; // a, b, C (upper triangle)
    using Basis = Eigen::Matrix<Real, terms, 1>;

    SurfaceFit(const Vec<Dim>& normal, Real h) : n_(normal), h_(h)
    {
        if constexpr (Dim == 2) {
            t_[0] = Vec<Dim>(-normal[1], normal[0]);
        } else if constexpr (Dim == 3) {
            // Any orthonormal pair in the tangent plane: the fit's curvature does not depend on it.
            const Vec<Dim> helper = std::abs(normal[0]) < 0.9 ? Vec<Dim>::UnitX() : Vec<Dim>::UnitY();
            t_[0] = normal.cross(helper).normalized();
            t_[1] = normal.cross(t_[0]);
        }
        A_.setZero();
        rhs_.setZero();
    }

    // d = x_j - x_i, weight W_ij.
    void add(const Vec<Dim>& d, Real weight)
    {
        const Basis q = basis(d);
        A_ += weight * q * q.transpose();
        rhs_ += weight * (n_.dot(d) / h_) * q;
        ++count_;
    }

    // False if the points do not determine a quadric (too few, or on a line).
    bool curvature(Real& kappa) const
    {
        if constexpr (Dim == 1) {
            return false;
        } else {
            if (count_ < terms + 1) return false;
            const Eigen::FullPivLU<Eigen::Matrix<Real, terms, terms>> lu(A_);
            if (lu.rank() < terms || lu.rcond() < 1e-10) return false;
            const Basis c = lu.solve(rhs_);
            if constexpr (Dim == 2) {
                const Real b = c[1];
                kappa = 2.0 * c[2] / (h_ * std::pow(1.0 + b * b, 1.5));
            } else {
                const Real b1 = c[1], b2 = c[2], c11 = c[3], c12 = c[4], c22 = c[5];
                kappa = 2.0 * ((1.0 + b2 * b2) * c11 - b1 * b2 * c12 + (1.0 + b1 * b1) * c22)
                        / (h_ * std::pow(1.0 + b1 * b1 + b2 * b2, 1.5));
            }
            return true;
        }
    }

private:
    Basis basis(const Vec<Dim>& d) const
    {
        Basis q;
        q[0] = 1.0;
        if constexpr (Dim == 2) {
            const Real s = t_[0].dot(d) / h_;
            q[1] = s;
            q[2] = s * s;
        } else if constexpr (Dim == 3) {
            const Real s1 = t_[0].dot(d) / h_, s2 = t_[1].dot(d) / h_;
            q[1] = s1;
            q[2] = s2;
            q[3] = s1 * s1;
            q[4] = s1 * s2;
            q[5] = s2 * s2;
        }
        return q;
    }

    Vec<Dim> n_;
    Real h_;
    Vec<Dim> t_[Dim > 1 ? Dim - 1 : 1];
    Eigen::Matrix<Real, terms, terms> A_;
    Basis rhs_;
    int count_ = 0;
};

} // namespace sph
