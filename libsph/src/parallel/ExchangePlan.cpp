// An exchange plan (see sph/parallel/ExchangePlan.hpp).
#include "sph/parallel/ExchangePlan.hpp"

#include "sph/core/Error.hpp"

#include <cstring>
#include <type_traits>
#include <string>

namespace sph {

ExchangePlan::ExchangePlan() : comm_(&Communicator::self()), sendCounts_{0}, recvCounts_{0} {}

ExchangePlan::ExchangePlan(const std::vector<std::vector<std::size_t>>& lists, std::size_t localSize,
                           const Communicator& comm)
    : comm_(&comm), localSize_(localSize)
{
    // Checked on every process before the collective part, so that a wrong list stops them all
    // with an error instead of leaving the others waiting for this one.
    std::string problem;
    if (lists.size() != std::size_t(comm.size())) {
        problem = std::to_string(lists.size()) + " send lists for " + std::to_string(comm.size()) + " processes";
    }
    for (const std::vector<std::size_t>& list : lists) {
        for (std::size_t i : list) {
            if (i >= localSize && problem.empty()) {
                problem = "entry " + std::to_string(i) + " listed, but the arrays have " + std::to_string(localSize);
            }
        }
        sendIndex_.insert(sendIndex_.end(), list.begin(), list.end());
        sendCounts_.push_back(list.size());
    }
    if (comm.sum((long long)!problem.empty()) > 0) {
        throw Error("ExchangePlan: " + (problem.empty() ? "the lists of another process are wrong" : problem)
                    + " (process " + std::to_string(comm.rank()) + ")");
    }
    recvCounts_ = comm.exchangeCounts(sendCounts_);
    for (std::size_t c : recvCounts_) received_ += c;
}

void ExchangePlan::checkField(std::size_t n) const
{
    if (n < localSize_) {
        throw Error("ExchangePlan: a field of " + std::to_string(n) + " entries, but the plan was made for "
                    + std::to_string(localSize_) + " particles");
    }
}

std::vector<unsigned char> ExchangePlan::exchangeColumns(const std::vector<Column>& columns) const
{
    std::size_t record = 0;
    for (const Column& c : columns) record += c.bytes;
    std::vector<unsigned char> send(sendIndex_.size() * record), recv(received_ * record);
    std::size_t offset = 0;
    for (const Column& c : columns) { // column by column: each a streaming gather
        const auto* from = static_cast<const unsigned char*>(c.data);
        unsigned char* to = send.data() + offset;
        // The sizes of the fields (int, double, 2D and 3D vectors) copied as constants, so that
        // each copy is a move or two, not a call.
        auto gather = [&](auto size) {
            constexpr std::size_t b = decltype(size)::value;
            for (std::size_t k = 0; k < sendIndex_.size(); ++k) std::memcpy(to + k * record, from + sendIndex_[k] * b, b);
        };
        switch (c.bytes) {
        case 4: gather(std::integral_constant<std::size_t, 4>{}); break;
        case 8: gather(std::integral_constant<std::size_t, 8>{}); break;
        case 16: gather(std::integral_constant<std::size_t, 16>{}); break;
        case 24: gather(std::integral_constant<std::size_t, 24>{}); break;
        default:
            for (std::size_t k = 0; k < sendIndex_.size(); ++k) {
                std::memcpy(to + k * record, from + sendIndex_[k] * c.bytes, c.bytes);
            }
        }
        offset += c.bytes;
    }
    if (record == 0) return recv;
    std::vector<std::size_t> sc(sendCounts_), rc(recvCounts_);
    for (std::size_t& c : sc) c *= record;
    for (std::size_t& c : rc) c *= record;
    comm_->exchange(send.data(), sc, recv.data(), rc);
    return recv;
}

} // namespace sph
