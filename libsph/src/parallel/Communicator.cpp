// Communicator and MpiSession (see sph/parallel/Communicator.hpp). SPH_HAVE_MPI is defined by
// libsph/CMakeLists.txt when MPI was found; this is the only file that includes mpi.h.
#include "sph/parallel/Communicator.hpp"

#include "sph/core/Error.hpp"

#include <climits>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>

#if defined(SPH_HAVE_MPI)
#include <mpi.h>
#endif

namespace sph {

namespace {
Communicator* worldCommunicator = nullptr; // set while an MpiSession lives
#if defined(SPH_HAVE_MPI)
bool sessionStarted = false;
#endif

enum class Op { Sum, Min, Max };

// In place over every process of MPI_COMM_WORLD when `mpi`; nothing to do alone.
template <class T>
void reduce(bool mpi, T* values, int count, Op op)
{
#if defined(SPH_HAVE_MPI)
    if (!mpi) return;
    const MPI_Datatype type = std::is_same_v<T, Real> ? MPI_DOUBLE : MPI_LONG_LONG;
    const MPI_Op o = op == Op::Sum ? MPI_SUM : op == Op::Min ? MPI_MIN : MPI_MAX;
    MPI_Allreduce(MPI_IN_PLACE, values, count, type, o, MPI_COMM_WORLD);
#else
    (void)mpi, (void)values, (void)count, (void)op;
#endif
}
} // namespace

const Communicator& Communicator::world()
{
    static const Communicator serial(0, 1, false);
    return worldCommunicator ? *worldCommunicator : serial;
}

const Communicator& Communicator::self()
{
    static const Communicator serial(0, 1, false);
    return serial;
}

long long Communicator::sum(long long x) const
{
    reduce(mpi_, &x, 1, Op::Sum);
    return x;
}

Real Communicator::sum(Real x) const
{
    reduce(mpi_, &x, 1, Op::Sum);
    return x;
}

Real Communicator::min(Real x) const
{
    reduce(mpi_, &x, 1, Op::Min);
    return x;
}

Real Communicator::max(Real x) const
{
    reduce(mpi_, &x, 1, Op::Max);
    return x;
}

void Communicator::sum(std::vector<long long>& values) const { reduce(mpi_, values.data(), int(values.size()), Op::Sum); }

void Communicator::sum(std::vector<Real>& values) const { reduce(mpi_, values.data(), int(values.size()), Op::Sum); }

void Communicator::min(std::vector<Real>& values) const { reduce(mpi_, values.data(), int(values.size()), Op::Min); }

void Communicator::max(std::vector<Real>& values) const { reduce(mpi_, values.data(), int(values.size()), Op::Max); }

void Communicator::barrier() const
{
#if defined(SPH_HAVE_MPI)
    if (mpi_) MPI_Barrier(MPI_COMM_WORLD);
#endif
}

void Communicator::checkPerRank(std::size_t n, const char* what) const
{
    if (n != std::size_t(size_)) {
        throw Error(std::string("Communicator::") + what + ": " + std::to_string(n) + " given, one per process ("
                    + std::to_string(size_) + ") expected");
    }
}

std::vector<std::size_t> Communicator::exchangeCounts(const std::vector<std::size_t>& sendCounts) const
{
    checkPerRank(sendCounts.size(), "exchangeCounts: send counts");
#if defined(SPH_HAVE_MPI)
    if (mpi_) {
        std::vector<unsigned long long> send(sendCounts.begin(), sendCounts.end()), recv(send.size());
        MPI_Alltoall(send.data(), 1, MPI_UNSIGNED_LONG_LONG, recv.data(), 1, MPI_UNSIGNED_LONG_LONG, MPI_COMM_WORLD);
        return std::vector<std::size_t>(recv.begin(), recv.end());
    }
#endif
    return sendCounts;
}

// MPI_Alltoallv rather than point-to-point messages to the neighbours alone: one call, no
// deadlock to design against, and the receive order (by rank) comes for free. Its cost grows with
// the number of processes (every pair exchanges a count, even zero), which is negligible at the
// few processes a run has so far; a run on hundreds would switch this function to
// MPI_Isend/MPI_Irecv between the processes with non-zero counts, callers unchanged.
void Communicator::exchangeBytes(const void* send, const std::vector<std::size_t>& sendCounts, void* recv,
                                 const std::vector<std::size_t>& recvCounts, std::size_t bytes) const
{
#if defined(SPH_HAVE_MPI)
    if (mpi_) {
        // Counts in entries of one contiguous type of `bytes` bytes: MPI's int counts then limit
        // the entries, not the bytes, to 2^31 - 1 per process.
        auto displacements = [](const std::vector<std::size_t>& counts, std::vector<int>& c, std::vector<int>& d) {
            std::size_t at = 0;
            for (std::size_t n : counts) {
                if (n > std::size_t(INT_MAX) || at > std::size_t(INT_MAX) - n) {
                    throw Error("Communicator::exchange: more than 2^31 - 1 entries to or from one process");
                }
                c.push_back(int(n));
                d.push_back(int(at));
                at += n;
            }
        };
        std::vector<int> sc, sd, rc, rd;
        displacements(sendCounts, sc, sd);
        displacements(recvCounts, rc, rd);
        MPI_Datatype type;
        MPI_Type_contiguous(int(bytes), MPI_BYTE, &type);
        MPI_Type_commit(&type);
        MPI_Alltoallv(send, sc.data(), sd.data(), type, recv, rc.data(), rd.data(), type, MPI_COMM_WORLD);
        MPI_Type_free(&type);
        return;
    }
#endif
    // Alone: what this process sends itself is what it receives.
    if (sendCounts[0] != recvCounts[0]) {
        throw Error("Communicator::exchange: " + std::to_string(sendCounts[0]) + " entries sent but "
                    + std::to_string(recvCounts[0]) + " expected back on one process");
    }
    if (sendCounts[0] > 0) std::memcpy(recv, send, sendCounts[0] * bytes);
}

void Communicator::allGatherBytes(const void* value, void* out, std::size_t bytes) const
{
#if defined(SPH_HAVE_MPI)
    if (mpi_) {
        MPI_Allgather(value, int(bytes), MPI_BYTE, out, int(bytes), MPI_BYTE, MPI_COMM_WORLD);
        return;
    }
#endif
    std::memcpy(out, value, bytes);
}

bool MpiSession::available()
{
#if defined(SPH_HAVE_MPI)
    return true;
#else
    return false;
#endif
}

MpiSession::MpiSession(int& argc, char**& argv)
{
#if defined(SPH_HAVE_MPI)
    if (sessionStarted) throw Error("MPI has been started already in this process (one MpiSession a process)");
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    sessionStarted = true;
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    worldCommunicator = new Communicator(rank, size, true);
#else
    (void)argc;
    (void)argv;
    throw Error("-parallel: this libsph was built without MPI. Install it (etc/installDependencies mpi: "
                "libopenmpi-dev openmpi-bin) and configure again (cmake -DSPH_WITH_MPI=ON)");
#endif
}

void MpiSession::abort(int code)
{
#if defined(SPH_HAVE_MPI)
    if (worldCommunicator) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
}

MpiSession::~MpiSession()
{
#if defined(SPH_HAVE_MPI)
    delete worldCommunicator;
    worldCommunicator = nullptr;
    MPI_Finalize();
#endif
}

} // namespace sph
