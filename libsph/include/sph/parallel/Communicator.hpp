#pragma once
// The processes of a run (issue #16): MPI_COMM_WORLD once an MpiSession has started (an
// application run with -parallel under mpirun), else this process alone. MPI stays out of the
// public headers (libsph links it privately): the collectives take and return plain values, and
// a build without MPI (SPH_WITH_MPI off, or MPI not found when configuring) has the serial
// communicator only, whose collectives return their argument.
//
// Every process of a communicator must call its collectives in the same order.
#include "sph/core/Export.hpp"
#include "sph/core/Types.hpp"

#include <cstddef>
#include <type_traits>
#include <vector>

namespace sph {

// Whether a T travels between processes as its bytes: trivially copyable types, and Eigen's
// fixed-size matrices (Vec, Mat: a plain array of scalars, which Eigen 3.4's user-written copy
// constructor hides from std::is_trivially_copyable).
template <class T>
struct IsBitwise : std::is_trivially_copyable<T> {};
template <class S, int R, int C, int O, int MR, int MC>
struct IsBitwise<Eigen::Matrix<S, R, C, O, MR, MC>>
    : std::bool_constant<R != Eigen::Dynamic && C != Eigen::Dynamic && std::is_arithmetic_v<S>> {};

class SPH_EXPORT Communicator {
public:
    // The run's processes: the world under an MpiSession, else this process alone.
    static const Communicator& world();
    // This process alone (a serial computation inside a parallel run).
    static const Communicator& self();

    int rank() const { return rank_; }
    int size() const { return size_; }
    bool master() const { return rank_ == 0; }

    // Reductions over every process of the communicator.
    long long sum(long long x) const;
    Real sum(Real x) const;
    Real min(Real x) const;
    Real max(Real x) const;
    // Element-wise, in place.
    void sum(std::vector<long long>& values) const;
    void sum(std::vector<Real>& values) const;
    void min(std::vector<Real>& values) const;
    void max(std::vector<Real>& values) const;
    void barrier() const;

    // All-to-all of plain arrays (IsBitwise<T>): sendPerRank[r] goes to process r (one array per
    // process, this one's included); returns what every process sent this one, concatenated in
    // rank order, and in receivedPerRank (if given) how many entries came from each.
    template <class T>
    std::vector<T> exchange(const std::vector<std::vector<T>>& sendPerRank,
                            std::vector<std::size_t>* receivedPerRank = nullptr) const;
    // How many entries each process sends this one, given how many this one sends each.
    std::vector<std::size_t> exchangeCounts(const std::vector<std::size_t>& sendCounts) const;
    // The same with the counts known both ways (a halo's are fixed between neighbour rebuilds, so
    // each field costs one message round): send holds sendCounts[0] entries for process 0, then
    // sendCounts[1] for process 1, ...; recv receives recvCounts[r] from each process r, in rank
    // order.
    template <class T>
    void exchange(const T* send, const std::vector<std::size_t>& sendCounts, T* recv,
                  const std::vector<std::size_t>& recvCounts) const;
    // Every process's value (IsBitwise<T>), in rank order.
    template <class T>
    std::vector<T> allGather(const T& value) const;

private:
    Communicator(int rank, int size, bool mpi) : rank_(rank), size_(size), mpi_(mpi) {}
    // sph::Error unless `n` (the length of a per-process argument of `what`) is size().
    void checkPerRank(std::size_t n, const char* what) const;
    void exchangeBytes(const void* send, const std::vector<std::size_t>& sendCounts, void* recv,
                       const std::vector<std::size_t>& recvCounts, std::size_t bytes) const;
    void allGatherBytes(const void* value, void* out, std::size_t bytes) const;
    int rank_ = 0, size_ = 1;
    bool mpi_ = false;
    friend class MpiSession;
};

// MPI for as long as the object lives: MPI_Init_thread with MPI_THREAD_FUNNELED (OpenMP threads
// inside a process, MPI called from its main thread only) and MPI_Finalize at the end; meanwhile
// Communicator::world() is MPI_COMM_WORLD. One per process.
class SPH_EXPORT MpiSession {
public:
    // Whether libsph was built with MPI.
    static bool available();
    // sph::Error, saying how to build with MPI, if it was not; or if a session exists already.
    MpiSession(int& argc, char**& argv);
    ~MpiSession();
    // Ends every process of the run with `code` (MPI_Abort): for an error on some processes
    // only, whose MPI_Finalize would wait for the others forever.
    [[noreturn]] static void abort(int code);
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
};

template <class T>
std::vector<T> Communicator::exchange(const std::vector<std::vector<T>>& sendPerRank,
                                      std::vector<std::size_t>* receivedPerRank) const
{
    checkPerRank(sendPerRank.size(), "exchange: arrays to send");
    std::vector<std::size_t> sendCounts;
    std::vector<T> send;
    for (const std::vector<T>& part : sendPerRank) {
        sendCounts.push_back(part.size());
        send.insert(send.end(), part.begin(), part.end());
    }
    const std::vector<std::size_t> recvCounts = exchangeCounts(sendCounts);
    std::size_t total = 0;
    for (std::size_t c : recvCounts) total += c;
    std::vector<T> recv(total);
    exchange(send.data(), sendCounts, recv.data(), recvCounts);
    if (receivedPerRank) *receivedPerRank = recvCounts;
    return recv;
}

template <class T>
void Communicator::exchange(const T* send, const std::vector<std::size_t>& sendCounts, T* recv,
                            const std::vector<std::size_t>& recvCounts) const
{
    static_assert(IsBitwise<T>::value, "Communicator::exchange: plain values only (IsBitwise)");
    checkPerRank(sendCounts.size(), "exchange: send counts");
    checkPerRank(recvCounts.size(), "exchange: receive counts");
    exchangeBytes(send, sendCounts, recv, recvCounts, sizeof(T));
}

template <class T>
std::vector<T> Communicator::allGather(const T& value) const
{
    static_assert(IsBitwise<T>::value, "Communicator::allGather: plain values only (IsBitwise)");
    std::vector<T> out(static_cast<std::size_t>(size_));
    allGatherBytes(&value, out.data(), sizeof(T));
    return out;
}

} // namespace sph
