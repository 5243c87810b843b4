#pragma once
// An axis-aligned box [lo, hi]: the bounding box of a process's particles, which the halo
// exchange measures the other processes' particles against (sph/parallel/Halo.hpp). A box that
// holds nothing is empty (lo = +inf, hi = -inf) and is infinitely far from every point.
#include "sph/core/Types.hpp"

#include <initializer_list>
#include <limits>
#include <vector>

namespace sph {

template <int Dim>
struct Box {
    Vec<Dim> lo = Vec<Dim>::Constant(std::numeric_limits<Real>::infinity());
    Vec<Dim> hi = Vec<Dim>::Constant(-std::numeric_limits<Real>::infinity());

    bool empty() const { return (lo.array() > hi.array()).any(); }
    void extend(const Vec<Dim>& x)
    {
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
    }
};

// The bounding box of the points of several arrays (a process's fluid and wall particles).
template <int Dim>
Box<Dim> boundingBox(std::initializer_list<const std::vector<Vec<Dim>>*> arrays)
{
    Box<Dim> b;
    for (const std::vector<Vec<Dim>>* a : arrays) {
        for (const Vec<Dim>& x : *a) b.extend(x);
    }
    return b;
}

// The squared distance from x to the nearest point of the box: 0 inside or on it, infinite if it
// is empty. Never more than the squared distance to a point p of the box as the neighbour search
// computes it, (p - x).squaredNorm(), even in floating point: per axis |x - lo| <= |x - p| for x
// below lo <= p (rounding is monotone), and so are the squares and their sum. A test against the
// box therefore cannot drop a pair the search would find.
template <int Dim>
Real squaredDistance(const Box<Dim>& b, const Vec<Dim>& x)
{
    if (b.empty()) return std::numeric_limits<Real>::infinity();
    Real s = 0.0;
    for (int d = 0; d < Dim; ++d) {
        const Real e = x[d] < b.lo[d] ? b.lo[d] - x[d] : x[d] > b.hi[d] ? x[d] - b.hi[d] : 0.0;
        s += e * e;
    }
    return s;
}

// The squared distance between the nearest points of two boxes: 0 if they touch or overlap,
// infinite if either is empty (used to skip a process whose box is far from every particle).
template <int Dim>
Real squaredDistance(const Box<Dim>& a, const Box<Dim>& b)
{
    if (a.empty() || b.empty()) return std::numeric_limits<Real>::infinity();
    Real s = 0.0;
    for (int d = 0; d < Dim; ++d) {
        const Real e = a.hi[d] < b.lo[d] ? b.lo[d] - a.hi[d] : b.hi[d] < a.lo[d] ? a.lo[d] - b.hi[d] : 0.0;
        s += e * e;
    }
    return s;
}

} // namespace sph
