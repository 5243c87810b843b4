// An exchange plan (see sph/parallel/ExchangePlan.hpp).
#include "sph/parallel/ExchangePlan.hpp"

#include "sph/core/Error.hpp"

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

} // namespace sph
