// Unit tests of the surface-tension models (methods-reference §1.9, §3.6): the curvature of a
// static circular disc of particles with kgf and fpm within 1% at the surface particles and a
// measurably worse plain SPH; the CSF force on half the disc equal to Young-Laplace's 2 sigma
// (the normalisation of the single-phase surface delta); the free-surface flag on the outer
// layer only; the capillary time step; and the selection errors.
// Pair data is built as the solver builds it: findNeighbours + buildPairData (Average).
#include "sph/core/Error.hpp"
#include "sph/kernels/Kernel.hpp"
#include "sph/particles/NeighbourList.hpp"
#include "sph/physics/SurfaceTension.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace {

using sph::Dictionary;
using sph::Real;
using Vec2 = sph::Vec<2>;

// A disc of radius R (its boundary: the particles' volumes end there) on concentric rings
// r_k = R - (k + 1/2) dx, each with round(2 pi r_k / dx) equally spaced particles, ring k turned
// by half a spacing against ring k-1; volume dx^2 each. The outer ring lies at R - dx/2, as the
// outer row of a block does in generateParticles.
struct Disc {
    static constexpr Real rho0 = 1000.0;
    Real dx, R, h;
    sph::FluidSystem<2> s;
    sph::NeighbourList list;
    sph::PairData<2> pairs;
    std::vector<Vec2> acceleration;

    std::string kernelType;

    Disc(Real dx_, Real R_, Real hOverDx = 1.3, std::string kernel_ = "cubicSpline")
        : dx(dx_), R(R_), h(hOverDx * dx_), kernelType(std::move(kernel_))
    {
        build();
    }

    // (Re)builds the pair data from the current positions.
    void build()
    {
        auto& f = s.fluid;
        if (!f.position.empty()) return pairUp();
        for (int k = 0;; ++k) {
            const Real r = R - (k + 0.5) * dx;
            if (r < 0.5 * dx) {
                if (r > -0.25 * dx) f.position.push_back(Vec2::Zero());
                break;
            }
            const int n = int(std::lround(2.0 * M_PI * r / dx));
            for (int m = 0; m < n; ++m) {
                const Real theta = 2.0 * M_PI * (m + 0.5 * (k % 2)) / n;
                f.position.push_back(Vec2(r * std::cos(theta), r * std::sin(theta)));
            }
        }
        const std::size_t np = f.position.size();
        f.resize(np);
        std::fill(f.mass.begin(), f.mass.end(), rho0 * dx * dx);
        std::fill(f.density.begin(), f.density.end(), rho0);
        std::fill(f.h.begin(), f.h.end(), h);
        s.dx = dx;
        s.rho0 = rho0;
        pairUp();
    }
    void pairUp()
    {
        auto& f = s.fluid;
        const std::size_t np = f.position.size();
        const auto kernel = sph::Kernel::New(Dictionary::parse("type " + kernelType + ";", "test"), 2);
        list = sph::findNeighbours<2>(f.position, kernel->radius(h));
        const std::vector<Real> V(np, dx * dx);
        sph::buildPairData<2>(*kernel, f.position, V, f.h, list, sph::PairSmoothing::Average, true, pairs);
        acceleration.assign(np, Vec2::Zero());
    }

    // Runs the model `csf` with correction `correction` on the disc.
    void apply(const std::string& correction, Real sigma = 0.072, const std::string& extra = "")
    {
        const Dictionary model = Dictionary::parse("type csf; sigma " + std::to_string(sigma) + "; " + extra,
                                                   "constant/physicalProperties");
        const Dictionary corr = Dictionary::parse("type " + correction + ";", "system/sphSchemes");
        auto st = sph::SurfaceTension::New(model, corr);
        std::fill(acceleration.begin(), acceleration.end(), Vec2::Zero());
        st->addAcceleration(s, pairs, acceleration);
    }
    Real radius(std::size_t i) const { return s.fluid.position[i].norm(); }
};

// Mean and largest |kappa_i r_i - 1| over the free-surface particles (the exact divergence of
// -r^ at radius r_i is 1/r_i; the outer ring lies at R - dx/2).
struct CurvatureError {
    Real mean = 0.0, max = 0.0;
    int count = 0;
};
// interface: against 1/R (the disc's boundary, dx/2 outside the outer ring) rather than 1/r_i.
CurvatureError surfaceCurvatureError(const Disc& d, bool interface = false)
{
    const auto& kappa = d.s.fluid.scalar("curvature");
    const auto& surface = d.s.fluid.integer("freeSurface");
    CurvatureError e;
    Real sum = 0.0;
    for (std::size_t i = 0; i < kappa.size(); ++i) {
        if (!surface[i]) continue;
        const Real rel = kappa[i] * (interface ? d.R : d.radius(i)) - 1.0;
        sum += rel;
        e.max = std::max(e.max, std::abs(rel));
        ++e.count;
    }
    e.mean = e.count ? std::abs(sum / e.count) : 1.0;
    return e;
}

} // namespace

// The free-surface flag (kernel sum below 0.75) marks the outer ring and nothing else.
TEST(SurfaceTension, FreeSurfaceIsTheOuterLayer)
{
    Disc d(2.5e-5, 0.56419e-3);
    d.apply("kgf");
    const auto& surface = d.s.fluid.integer("freeSurface");
    for (std::size_t i = 0; i < surface.size(); ++i) {
        const bool outer = d.radius(i) > d.R - d.dx;
        EXPECT_EQ(surface[i], outer ? 1 : 0) << "particle at r = " << d.radius(i) / d.dx << " dx";
    }
}

// kgf and fpm: the mean curvature of the surface particles of a static disc within 1% of 1/r,
// at the droplet's size and at the benchmark's three resolutions (R = 11, 23 and 45 dx), and
// every particle within 3% (the spread comes from the direction of the normals, whose error of
// ~0.003 rad varies over a few dx along the surface). Plain SPH, whose divergence over the
// truncated reliable-normal neighbourhood is not even zeroth-order consistent, is off by more
// than 10% on average.
TEST(SurfaceTension, DiscCurvatureWithCorrectionsAndWithout)
{
    for (const Real dx : {5e-5, 2.5e-5, 1.25e-5}) {
        for (const std::string corr : {"kgf", "fpm"}) {
            SCOPED_TRACE(corr + " dx " + std::to_string(dx));
            Disc d(dx, 0.56419e-3);
            d.apply(corr);
            const CurvatureError e = surfaceCurvatureError(d);
            EXPECT_GT(e.count, int(6.0 * d.R / dx)); // the whole outer ring (2 pi R / dx)
            EXPECT_LT(e.mean, 0.01);
            EXPECT_LT(e.max, 0.03);
        }
        SCOPED_TRACE("none dx " + std::to_string(dx));
        Disc none(dx, 0.56419e-3);
        none.apply("none");
        EXPECT_GT(surfaceCurvatureError(none).mean, 0.10);
    }
}

// The normalisation of the single-phase surface delta: the CSF force on the upper half of the
// disc, sum_i m_i a_i . y over y > 0, must balance the pressure sigma/R on its chord 2R, i.e.
// be -2 sigma (Young-Laplace). Without the factor 1/(1 - c~_s) it would be about -sigma.
TEST(SurfaceTension, ForceOnHalfTheDiscIsTwoSigma)
{
    for (const std::string corr : {"kgf", "fpm"}) {
        SCOPED_TRACE(corr);
        const Real sigma = 0.072;
        Disc d(2.5e-5, 0.56419e-3);
        d.apply(corr, sigma);
        Real fy = 0.0, fx = 0.0;
        for (std::size_t i = 0; i < d.acceleration.size(); ++i) {
            const Real m = d.s.fluid.mass[i];
            if (d.s.fluid.position[i].y() > 0) fy += m * d.acceleration[i].y();
            fx += m * d.acceleration[i].x();
        }
        // Measured +3%: the midpoint rule of the delta's profile at h = 1.3 dx.
        EXPECT_NEAR(fy / (-2.0 * sigma), 1.0, 0.05);
        EXPECT_NEAR(fx / sigma, 0.0, 1e-3); // no net force on the whole (nearly symmetric) disc
    }
}

// `curvature surfaceFit`: the quadric fitted to the surface particles' positions, moved dx/2
// outwards to the disc's boundary, gives its curvature 1/R within 1% on average with kgf normals, with the paper's kernel and
// with the droplet tutorial's (Wendland C2, h = 1.5 dx); the force on half the disc is 2 sigma.
TEST(SurfaceTension, DiscCurvatureFromTheSurfaceFit)
{
    for (const auto& [kernel, hOverDx] : {std::pair<std::string, Real>{"cubicSpline", 1.3}, {"wendlandC2", 1.5}}) {
        Real coarser = 0.0;
        for (const Real dx : {5e-5, 2.5e-5, 1.25e-5}) {
            SCOPED_TRACE(kernel + " dx " + std::to_string(dx));
            Disc d(dx, 0.56419e-3, hOverDx, kernel);
            d.apply("kgf", 0.072, "curvature surfaceFit;");
            const CurvatureError e = surfaceCurvatureError(d, true);
            EXPECT_GT(e.count, int(6.0 * d.R / dx));
            EXPECT_LT(e.mean, 0.01); // second order in dx: 0.7% at R = 11 dx, 0.04% at R = 45 dx
            EXPECT_LT(e.max, 0.03);
            std::printf("%s dx %g: mean %.4f max %.4f\n", kernel.c_str(), dx, e.mean, e.max);
            if (coarser > 0) EXPECT_GT(coarser / e.mean, 3.0); // second order: 4 per halving
            coarser = e.mean;
            if (dx != 2.5e-5) continue;
            Real fy = 0.0;
            for (std::size_t i = 0; i < d.acceleration.size(); ++i) {
                if (d.s.fluid.position[i].y() > 0) fy += d.s.fluid.mass[i] * d.acceleration[i].y();
            }
            std::printf("  force on half the disc / 2 sigma = %.4f\n", fy / (-2.0 * 0.072));
            EXPECT_NEAR(fy / (-2.0 * 0.072), 1.0, 0.05);
        }
    }
}

// Why surfaceFit: push one particle of the outer ring outwards by dx/5. The fit reads a bump
// (its curvature rises) and pulls it back harder; the divergence of the colour normals reads a
// dent (the particle's own colour falls, and its neighbours' normals turn away from it), and
// the force on the particle drops, which lets the bump grow.
TEST(SurfaceTension, AnOutwardBumpIsPulledBackByTheSurfaceFit)
{
    for (const std::string mode : {"surfaceFit", "divergence"}) {
        SCOPED_TRACE(mode);
        Disc d(2.5e-5, 0.56419e-3, 1.5, "wendlandC2");
        const std::size_t i = 0; // on the outer ring, at angle 0
        d.apply("kgf", 0.072, "curvature " + mode + ";");
        const Real before = d.s.fluid.scalar("curvature")[i];
        const Real pullBefore = -d.acceleration[i].dot(d.s.fluid.position[i].normalized());
        d.s.fluid.position[i] *= 1.0 + 0.2 * d.dx / d.radius(i);
        d.build();
        d.apply("kgf", 0.072, "curvature " + mode + ";");
        const Real after = d.s.fluid.scalar("curvature")[i];
        const Real pullAfter = -d.acceleration[i].dot(d.s.fluid.position[i].normalized());
        if (mode == "surfaceFit") {
            EXPECT_GT(after, 1.5 * before);
            EXPECT_GT(pullAfter, 1.2 * pullBefore);
        } else {
            EXPECT_LT(after, before);
        }
    }
}

// zeroNetForce: on a disordered disc the particle sum of the surface force is not zero (the
// curvature noise), and the model removes it, to round-off; `zeroNetForce no` keeps it.
TEST(SurfaceTension, NoNetForceOnADisorderedDrop)
{
    Disc d(2.5e-5, 0.56419e-3, 1.5, "wendlandC2");
    std::uint64_t state = 12345;
    for (auto& x : d.s.fluid.position) {
        for (int c = 0; c < 2; ++c) {
            state = state * 6364136223846793005ULL + 1442695040888963407ULL;
            x[c] += 0.1 * d.dx * (Real(state >> 11) / Real(1ULL << 53) - 0.5);
        }
    }
    d.build();
    for (const bool zero : {true, false}) {
        d.apply("kgf", 0.072, std::string("curvature surfaceFit; zeroNetForce ") + (zero ? "yes;" : "no;"));
        Vec2 net = Vec2::Zero();
        Real scale = 0.0;
        for (std::size_t i = 0; i < d.acceleration.size(); ++i) {
            net += d.s.fluid.mass[i] * d.acceleration[i];
            scale += d.s.fluid.mass[i] * d.acceleration[i].norm();
        }
        if (zero) EXPECT_LT(net.norm(), 1e-12 * scale);
        else EXPECT_GT(net.norm(), 1e-4 * scale);
    }
}

// Normals point into the drop (n^ = -r^ at the surface).
TEST(SurfaceTension, NormalsPointInwards)
{
    Disc d(2.5e-5, 0.56419e-3);
    d.apply("kgf");
    const auto& n = d.s.fluid.vector("normal");
    const auto& surface = d.s.fluid.integer("freeSurface");
    for (std::size_t i = 0; i < n.size(); ++i) {
        if (!surface[i]) continue;
        const Vec2 inward = -d.s.fluid.position[i].normalized();
        EXPECT_GT(n[i].dot(inward), 0.999);
    }
}

TEST(SurfaceTension, CapillaryTimeStep)
{
    const auto st = sph::SurfaceTension::New(Dictionary::parse("type csf; sigma 0.072;", "p"),
                                             Dictionary::parse("type kgf;", "s"));
    const Real h = 3.25e-5;
    EXPECT_NEAR(st->stableStep(1000.0, h), 0.25 * std::sqrt(1000.0 * h * h * h / (2 * M_PI * 0.072)), 1e-18);
    EXPECT_DOUBLE_EQ(st->sigma(), 0.072);
    EXPECT_EQ(st->type(), "csf");
}

TEST(SurfaceTension, SelectionErrors)
{
    const Dictionary corr = Dictionary::parse("type kgf;", "system/sphSchemes");
    auto message = [&](const std::string& text) {
        try {
            sph::SurfaceTension::New(Dictionary::parse(text, "constant/physicalProperties"), corr);
        } catch (const sph::Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("type csff; sigma 0.07;").find("Unknown surfaceTension 'csff'"), std::string::npos);
    EXPECT_NE(message("type csff; sigma 0.07;").find("did you mean 'csf'"), std::string::npos);
    EXPECT_NE(message("type csf; sigma -0.07;").find("sigma must be positive"), std::string::npos);
    EXPECT_NE(message("type csf; sigma 0.07; sigmaa 1;").find("Unknown keyword 'sigmaa'"), std::string::npos);
    EXPECT_NE(message("type csf; sigma 0.07; freeSurface 1.5;").find("freeSurface must lie in"), std::string::npos);
}
