#pragma once
// The halo of a process in a -parallel run (issue #16): copies of the other processes' particles
// near its own, so that the neighbour search and the pair loops of its particles see every
// neighbour. A process sends another the particles within `width` of that one's box: the bounding
// box of its particles, all sets together (an rcb subdomain's or an sfc piece's particles alike;
// gatherBoxes), with width = kernel radius + Verlet skin. Lists made at a neighbour rebuild then
// hold, until the next, the partner of every pair that comes within the radius (each particle
// moves less than half the skin in between), and serve every field exchange: positions,
// velocities, densities, pressures, the corrections' per-particle data.
//
// Halo particle k is the same particle in every exchange: they come by source process, then in
// the source's order. A periodic image could later be one more send-list entry, to this process
// or another (the plan allows sending to oneself), with the period added to its position.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"
#include "sph/parallel/Box.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/parallel/ExchangePlan.hpp"

#include <cstddef>
#include <vector>

namespace sph {

// Every process's box, in rank order (collective).
template <int Dim>
SPH_EXPORT std::vector<Box<Dim>> gatherBoxes(const Box<Dim>& mine, const Communicator& comm = Communicator::world());

// For each process q other than `self`, the points (ascending indices) within width of boxes[q]
// (squared distance <= width^2); the list of `self` and of empty boxes are empty.
template <int Dim>
SPH_EXPORT std::vector<std::vector<std::size_t>> haloSendLists(const std::vector<Vec<Dim>>& positions,
                                                               const std::vector<Box<Dim>>& boxes, int self,
                                                               Real width);

// The halo of one particle set (one object for the fluid, one for the walls, the boxes shared).
template <int Dim>
class SPH_EXPORT HaloExchange {
public:
    // No halo: on one process, nothing to send or receive.
    HaloExchange() = default;
    // The lists for this process's `positions` (its particles of the set, owned), boxes from
    // gatherBoxes. Collective. sph::Error if width is negative or not finite, or if there is not
    // one box per process.
    HaloExchange(const std::vector<Vec<Dim>>& positions, const std::vector<Box<Dim>>& boxes, Real width,
                 const Communicator& comm = Communicator::world());

    // Particles of the set owned here (what the lists index) and received as halo.
    std::size_t owned() const { return plan_.localSize(); }
    std::size_t size() const { return plan_.received(); }
    const ExchangePlan& plan() const { return plan_; }

    // The halo's values of a per-particle field (its owned values first, at least owned()).
    // Collective, as every exchange below.
    template <class T>
    std::vector<T> exchange(const std::vector<T>& field) const
    {
        return plan_.exchange(field);
    }
    // field, with owned() entries (the first call after a rebuild) or owned() + size() (later
    // ones), becomes its owned values followed by the halo's fresh ones.
    template <class T>
    void update(std::vector<T>& field) const
    {
        checkUpdate(field.size());
        field.resize(owned() + size());
        plan_.exchange(field, field.data() + owned());
    }

private:
    // sph::Error for a field of n entries that is neither owned() nor owned() + size() long.
    void checkUpdate(std::size_t n) const;

    ExchangePlan plan_;
};

extern template class HaloExchange<1>;
extern template class HaloExchange<2>;
extern template class HaloExchange<3>;

} // namespace sph
