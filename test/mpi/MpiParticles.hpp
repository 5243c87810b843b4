#pragma once
// Particles for the MPI tests of the halo and the migration: the same jittered lattice on every
// process, a fluid block on a wall layer, with ids 0 .. fluid + wall - 1 (the wall after the
// fluid), and field values that are functions of the id alone, with every bit used, so that a
// value that arrives anywhere can be checked exactly.
#include "sph/parallel/Communicator.hpp"
#include "sph/particles/ParticleSet.hpp"

#include <cmath>
#include <random>
#include <vector>

namespace sph::test {

// The value of a field for particle `id` (salt tells the fields apart).
inline Real valueOf(Index id, int salt) { return std::sqrt(Real(id) + 0.25 * salt + 0.1) / (salt + 3); }

template <int Dim>
Vec<Dim> vectorOf(Index id, int salt)
{
    Vec<Dim> v;
    for (int d = 0; d < Dim; ++d) v[d] = valueOf(id, salt + 10 * d);
    return v;
}

template <int Dim>
Mat<Dim> matrixOf(Index id)
{
    Mat<Dim> m;
    for (int a = 0; a < Dim; ++a)
        for (int b = 0; b < Dim; ++b) m(a, b) = valueOf(id, 40 + a * Dim + b);
    return m;
}

// The whole lattice (dx 1, jittered by up to 0.2): side^Dim fluid particles from 2 up along the
// last axis, on two wall layers at 0 and 1 that reach one particle beyond the fluid each side.
template <int Dim>
void lattice(int side, std::vector<Vec<Dim>>& fluid, std::vector<Vec<Dim>>& wall)
{
    std::mt19937 rng(11);
    std::uniform_real_distribution<Real> jitter(-0.2, 0.2);
    fluid.clear();
    wall.clear();
    const int n = side + 2; // coordinates -1 .. side an axis
    int cells = 1;
    for (int d = 0; d < Dim; ++d) cells *= n;
    for (int k = 0; k < cells; ++k) {
        int c[Dim];
        bool inside = true; // within the fluid's extent along the other axes
        for (int d = 0, r = k; d < Dim; ++d, r /= n) {
            c[d] = r % n - 1;
            if (d < Dim - 1) inside = inside && c[d] >= 0 && c[d] < side;
        }
        Vec<Dim> x;
        for (int d = 0; d < Dim; ++d) x[d] = c[d] + jitter(rng);
        const int last = c[Dim - 1];
        if (inside && last >= 0 && last < side) {
            x[Dim - 1] += 2;
            fluid.push_back(x);
        } else if (last < 1) {
            x[Dim - 1] = last + 1;
            wall.push_back(x);
        }
    }
}

// This process's share of a whole set, with ids first + k and every field set from the id: the
// particles k with k % size == rank (scattered over the domain), or, given a holder, all of them
// on that process and none elsewhere. Named fields only where there are particles (a process
// without them takes them on when particles arrive).
template <int Dim>
ParticleSet<Dim> share(const std::string& name, const std::vector<Vec<Dim>>& all, Index first,
                       const Communicator& comm, int holder = -1)
{
    ParticleSet<Dim> set(name);
    for (std::size_t k = 0; k < all.size(); ++k) {
        const int owner = holder >= 0 ? holder : int(k % std::size_t(comm.size()));
        if (owner != comm.rank()) continue;
        set.resize(set.size() + 1);
        const std::size_t i = set.size() - 1;
        const Index id = first + Index(k);
        set.position[i] = all[k];
        set.id[i] = id;
        set.velocity[i] = vectorOf<Dim>(id, 1);
        set.density[i] = valueOf(id, 2);
        set.mass[i] = valueOf(id, 3);
        set.scalar("colour")[i] = valueOf(id, 4);
        set.vector("normal")[i] = vectorOf<Dim>(id, 5);
        set.integer("fallbackLevel")[i] = int(id % 5);
    }
    set.pressure.clear(); // unused: stays empty everywhere
    return set;
}

} // namespace sph::test
