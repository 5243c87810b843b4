#pragma once
// Which entries of a per-particle array go to which process: fixed once, then applied to every
// array of the particles (positions, velocities, densities, ids, correction matrices), so that
// received entry k is the same particle in each. The halo (sph/parallel/Halo.hpp) keeps one
// between neighbour rebuilds; a migration (sph/parallel/Migration.hpp) uses one for all the
// fields of a set. What a process receives comes by source rank, then in the source's list order.
#include "sph/core/Export.hpp"
#include "sph/parallel/Communicator.hpp"

#include <cstddef>
#include <vector>

namespace sph {

class SPH_EXPORT ExchangePlan {
public:
    // Nothing sent or received, on this process alone.
    ExchangePlan();
    // lists[r]: the local entries process r receives, in the order it receives them (one list per
    // process; this process's own is what it keeps, or copies to itself). localSize: the length of
    // the arrays the lists index. Collective: one exchange of counts. sph::Error, on every
    // process, for an index outside the arrays or not one list per process on any of them.
    ExchangePlan(const std::vector<std::vector<std::size_t>>& lists, std::size_t localSize,
                 const Communicator& comm = Communicator::world());

    std::size_t localSize() const { return localSize_; }
    std::size_t sent() const { return sendIndex_.size(); }
    std::size_t received() const { return received_; }
    const std::vector<std::size_t>& sentPerRank() const { return sendCounts_; }
    const std::vector<std::size_t>& receivedPerRank() const { return recvCounts_; }
    const Communicator& communicator() const { return *comm_; }

    // The entries of `field` (at least localSize() of them) that the lists pick, delivered:
    // writes the received() entries this process receives to out. Collective. A field too short
    // is a programming error, thrown on its process alone (the run then ends under mpirun).
    template <class T>
    void exchange(const std::vector<T>& field, T* out) const
    {
        checkField(field.size());
        std::vector<T> send(sendIndex_.size());
        for (std::size_t k = 0; k < send.size(); ++k) send[k] = field[sendIndex_[k]];
        comm_->exchange(send.data(), sendCounts_, out, recvCounts_);
    }
    template <class T>
    std::vector<T> exchange(const std::vector<T>& field) const
    {
        std::vector<T> out(received_);
        exchange(field, out.data());
        return out;
    }

    // Several fields in one message round. Each column is a field's array (data, bytes an
    // entry; at least localSize() entries); the returned buffer holds the received() records,
    // in the order exchange() delivers them, each the columns' values one after another
    // (record bytes = the sum of the columns'). Collective.
    struct Column {
        const void* data;
        std::size_t bytes;
    };
    std::vector<unsigned char> exchangeColumns(const std::vector<Column>& columns) const;

private:
    // sph::Error if a field of n entries is shorter than the arrays the lists index.
    void checkField(std::size_t n) const;

    const Communicator* comm_;
    std::size_t localSize_ = 0, received_ = 0;
    std::vector<std::size_t> sendIndex_; // the lists, concatenated in rank order
    std::vector<std::size_t> sendCounts_, recvCounts_;
};

} // namespace sph
