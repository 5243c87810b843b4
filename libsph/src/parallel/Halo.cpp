// Halo send lists and exchange (see sph/parallel/Halo.hpp).
#include "sph/parallel/Halo.hpp"

#include "sph/core/Error.hpp"

#include <array>
#include <cmath>
#include <string>

namespace sph {

template <int Dim>
std::vector<Box<Dim>> gatherBoxes(const Box<Dim>& mine, const Communicator& comm)
{
    // As plain numbers: a Box of Eigen vectors is not a trivially copyable type.
    std::array<Real, 2 * Dim> packed;
    for (int d = 0; d < Dim; ++d) {
        packed[std::size_t(d)] = mine.lo[d];
        packed[std::size_t(Dim + d)] = mine.hi[d];
    }
    std::vector<Box<Dim>> boxes;
    for (const auto& p : comm.allGather(packed)) {
        Box<Dim> b;
        for (int d = 0; d < Dim; ++d) {
            b.lo[d] = p[std::size_t(d)];
            b.hi[d] = p[std::size_t(Dim + d)];
        }
        boxes.push_back(b);
    }
    return boxes;
}

template <int Dim>
std::vector<std::vector<std::size_t>> haloSendLists(const std::vector<Vec<Dim>>& positions,
                                                    const std::vector<Box<Dim>>& boxes, int self, Real width)
{
    if (!(width >= 0.0) || !std::isfinite(width)) {
        throw Error("halo: the width (kernel radius + skin) must be finite and at least 0, not "
                    + std::to_string(width));
    }
    const Real w2 = width * width;
    Box<Dim> mine;
    for (const Vec<Dim>& x : positions) mine.extend(x);
    std::vector<std::vector<std::size_t>> lists(boxes.size());
    for (std::size_t q = 0; q < boxes.size(); ++q) {
        // A box farther than the width from all these points needs none of them (its distance to
        // this box is at most each point's, see squaredDistance).
        if (int(q) == self || squaredDistance(mine, boxes[q]) > w2) continue;
        for (std::size_t i = 0; i < positions.size(); ++i) {
            if (squaredDistance(boxes[q], positions[i]) <= w2) lists[q].push_back(i);
        }
    }
    return lists;
}

template <int Dim>
HaloExchange<Dim>::HaloExchange(const std::vector<Vec<Dim>>& positions, const std::vector<Box<Dim>>& boxes,
                                Real width, const Communicator& comm)
{
    if (boxes.size() != std::size_t(comm.size())) {
        throw Error("halo: " + std::to_string(boxes.size()) + " subdomain boxes for " + std::to_string(comm.size())
                    + " processes (gatherBoxes gives one per process)");
    }
    plan_ = ExchangePlan(haloSendLists(positions, boxes, comm.rank(), width), positions.size(), comm);
}

template <int Dim>
void HaloExchange<Dim>::checkUpdate(std::size_t n) const
{
    if (n != owned() && n != owned() + size()) {
        throw Error("halo update: a field of " + std::to_string(n) + " entries; the halo was built for "
                    + std::to_string(owned()) + " owned particles and " + std::to_string(size())
                    + " halo ones (one or the other, or both)");
    }
}

#define SPH_HALO_INSTANTIATE(D)                                                                                  \
    template SPH_EXPORT std::vector<Box<D>> gatherBoxes<D>(const Box<D>&, const Communicator&);                 \
    template SPH_EXPORT std::vector<std::vector<std::size_t>> haloSendLists<D>(                                 \
        const std::vector<Vec<D>>&, const std::vector<Box<D>>&, int, Real);                                     \
    template class HaloExchange<D>;
SPH_HALO_INSTANTIATE(1)
SPH_HALO_INSTANTIATE(2)
SPH_HALO_INSTANTIATE(3)
#undef SPH_HALO_INSTANTIATE

} // namespace sph
