// Domain decomposition (issue #16), on one process: every particle in exactly one subdomain,
// counts within one particle of n / subdomains, rcb subdomains separated by their cuts, the
// answer independent of the particles' order, and system/decomposeParDict's errors. The same
// on 2 and 3 processes: test/mpi/testMpiDecomposition.cpp.
#include "sph/case/Case.hpp"
#include "sph/core/Error.hpp"
#include "sph/parallel/Decomposition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>

#include <unistd.h>

using namespace sph;
using Method = DecompositionSettings::Method;

namespace {

// A jittered or exact lattice of about n points in the unit box (a lattice: many ties).
template <int Dim>
std::vector<Vec<Dim>> points(std::size_t n, bool jitter, unsigned seed = 1)
{
    const int side = std::max(1, int(std::ceil(std::pow(double(n), 1.0 / Dim))));
    std::mt19937 rng(seed);
    std::uniform_real_distribution<Real> u(-0.3, 0.3);
    std::vector<Vec<Dim>> x;
    for (std::size_t k = 0; x.size() < n; ++k) {
        Vec<Dim> p;
        std::size_t r = k;
        for (int d = 0; d < Dim; ++d) {
            p[d] = (Real(r % std::size_t(side)) + (jitter ? u(rng) : 0.0)) / side;
            r /= std::size_t(side);
        }
        x.push_back(p);
    }
    return x;
}

std::vector<Index> idsOf(std::size_t n, Index offset = 100)
{
    std::vector<Index> ids(n);
    std::iota(ids.begin(), ids.end(), offset);
    return ids;
}

template <int Dim>
void expectPartition(std::size_t n, int parts, Method method, bool jitter)
{
    SCOPED_TRACE(std::to_string(Dim) + "D, " + std::to_string(n) + " particles, " + std::to_string(parts)
                 + (method == Method::Rcb ? " rcb" : " sfc") + (jitter ? " jittered" : " lattice"));
    const auto x = points<Dim>(n, jitter);
    const auto part = decompose<Dim>(x, idsOf(n), parts, method, Communicator::self());
    ASSERT_EQ(part.size(), n);
    std::vector<long long> count(std::size_t(parts), 0);
    for (int p : part) {
        ASSERT_GE(p, 0);
        ASSERT_LT(p, parts);
        ++count[std::size_t(p)];
    }
    const auto [lo, hi] = std::minmax_element(count.begin(), count.end());
    EXPECT_LE(*hi - *lo, 1) << "counts not balanced";
}

} // namespace

TEST(Decomposition, EveryParticleInOneSubdomainWithBalancedCounts)
{
    for (Method m : {Method::Rcb, Method::Sfc}) {
        for (int parts : {1, 2, 3, 4, 7}) {
            for (std::size_t n : {std::size_t(0), std::size_t(1), std::size_t(5), std::size_t(1000)}) {
                for (bool jitter : {false, true}) {
                    expectPartition<1>(n, parts, m, jitter);
                    expectPartition<2>(n, parts, m, jitter);
                    expectPartition<3>(n, parts, m, jitter);
                }
            }
        }
    }
}

// rcb: the first cut of a 2 x 1 box is across x; every particle of subdomain 0 lies at or left of
// every particle of subdomain 1 (ties on the cut split by id).
TEST(Decomposition, RcbCutsAcrossTheLongestSide)
{
    std::vector<Vec<2>> x;
    for (int i = 0; i < 40; ++i) {
        for (int j = 0; j < 20; ++j) x.push_back(Vec<2>(0.05 * i, 0.05 * j));
    }
    const auto part = decompose<2>(x, idsOf(x.size()), 2, Method::Rcb, Communicator::self());
    Real right0 = -1, left1 = 10;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (part[i] == 0) right0 = std::max(right0, x[i][0]);
        else left1 = std::min(left1, x[i][0]);
    }
    EXPECT_LE(right0, left1);
    EXPECT_NEAR(right0, 0.95, 1e-12); // 400 particles a side: 20 columns
    // Four subdomains: the halves are cut again across their own longest side (both square: x
    // first, as the lower axis), each a 10 x 20 block of the lattice.
    const auto four = decompose<2>(x, idsOf(x.size()), 4, Method::Rcb, Communicator::self());
    for (int p = 0; p < 4; ++p) {
        Real xmin = 10, xmax = -1;
        for (std::size_t i = 0; i < x.size(); ++i) {
            if (four[i] != p) continue;
            xmin = std::min(xmin, x[i][0]);
            xmax = std::max(xmax, x[i][0]);
        }
        EXPECT_NEAR(xmax - xmin, 0.45, 1e-12) << "subdomain " << p;
    }
}

// The subdomain of a particle depends on the particles, not on their order in the arrays.
TEST(Decomposition, IndependentOfTheParticleOrder)
{
    for (Method m : {Method::Rcb, Method::Sfc}) {
        const auto x = points<3>(500, false); // a lattice: ties everywhere
        const auto ids = idsOf(x.size());
        const auto part = decompose<3>(x, ids, 3, m, Communicator::self());
        std::vector<std::size_t> order(x.size());
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), std::mt19937(7));
        std::vector<Vec<3>> y;
        std::vector<Index> yid;
        for (std::size_t k : order) {
            y.push_back(x[k]);
            yid.push_back(ids[k]);
        }
        const auto shuffled = decompose<3>(y, yid, 3, m, Communicator::self());
        for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(shuffled[k], part[order[k]]) << "particle " << yid[k];
    }
}

TEST(Decomposition, SfcSubdomainsAreConsecutivePiecesOfTheCurve)
{
    // On a 16 x 16 lattice the Morton curve visits 4 x 4 quadrants one after the other: with 4
    // subdomains each is one quadrant.
    std::vector<Vec<2>> x;
    for (int i = 0; i < 16; ++i) {
        for (int j = 0; j < 16; ++j) x.push_back(Vec<2>(i, j));
    }
    const auto part = decompose<2>(x, idsOf(x.size()), 4, Method::Sfc, Communicator::self());
    for (std::size_t k = 0; k < x.size(); ++k) {
        const int quadrant = 2 * (x[k][0] >= 8) + (x[k][1] >= 8);
        EXPECT_EQ(part[k], quadrant) << "point (" << x[k][0] << " " << x[k][1] << ")";
    }
}

// Weights: with the particles of the left half weighing 3 and the right half's 1, the cut of rcb
// into 2 moves left, to a third of the row, where the weights balance; with sfc too, the two
// subdomains weigh the same to one particle's weight.
TEST(Decomposition, WeightsMoveTheCutToEqualWeights)
{
    const std::size_t n = 400;
    std::vector<Vec<2>> x;
    std::vector<long long> w;
    for (std::size_t i = 0; i < n; ++i) {
        x.push_back(Vec<2>(Real(i), 0.5 * Real(i % 2)));
        w.push_back(i < n / 2 ? 3 : 1);
    }
    for (Method m : {Method::Rcb, Method::Sfc}) {
        const std::vector<int> part = decompose<2>(x, idsOf(n), w, 2, m, Communicator::self());
        long long weight[2] = {0, 0};
        std::size_t count[2] = {0, 0};
        for (std::size_t i = 0; i < n; ++i) {
            weight[part[i]] += w[i];
            ++count[part[i]];
        }
        EXPECT_LE(std::abs(weight[0] - weight[1]), 3) << "weights " << weight[0] << " and " << weight[1];
        if (m != Method::Rcb) continue;
        EXPECT_NEAR(double(count[0]), double(n) / 3.0, 2.0) << "the lighter side gets more particles";
        for (std::size_t i = 0; i + 1 < n; ++i) EXPECT_LE(part[i], part[i + 1]) << "a cut across the row";
    }
    // Unit weights are the count decomposition.
    EXPECT_EQ(decompose<2>(x, idsOf(n), std::vector<long long>(n, 1), 3, Method::Rcb, Communicator::self()),
              decompose<2>(x, idsOf(n), 3, Method::Rcb, Communicator::self()));
    EXPECT_THROW(decompose<2>(x, idsOf(n), std::vector<long long>(n, 0), 2, Method::Rcb, Communicator::self()), Error);
    EXPECT_THROW(decompose<2>(x, idsOf(n), std::vector<long long>(3, 1), 2, Method::Rcb, Communicator::self()), Error);
}

TEST(Decomposition, BadInput)
{
    const std::vector<Vec<2>> x{Vec<2>(0, 0), Vec<2>(1, std::nan(""))};
    EXPECT_THROW(decompose<2>(x, idsOf(2), 2, Method::Rcb, Communicator::self()), Error);
    EXPECT_THROW(decompose<2>({Vec<2>(0, 0)}, idsOf(2), 2, Method::Rcb, Communicator::self()), Error);
    EXPECT_THROW(decompose<2>({Vec<2>(0, 0)}, idsOf(1), 0, Method::Rcb, Communicator::self()), Error);
}

TEST(Decomposition, DecomposeParDict)
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("sphDecompose" + std::to_string(::getpid()));
    fs::create_directories(dir / "system");
    {
        Case c(dir); // no file: rcb over the processes
        const DecompositionSettings s = readDecomposition(c, 3);
        EXPECT_EQ(s.subdomains, 3);
        EXPECT_EQ(s.method, Method::Rcb);
    }
    auto errorOf = [&](const std::string& text, int processes) -> std::string {
        std::ofstream(dir / "system" / "decomposeParDict") << text;
        Case c(dir);
        try {
            readDecomposition(c, processes);
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_EQ(errorOf("numberOfSubdomains 2;\nmethod sfc;\n", 2), "");
    {
        Case c(dir);
        EXPECT_EQ(readDecomposition(c, 2).method, Method::Sfc);
    }
    const std::string count = errorOf("method rcb;\nnumberOfSubdomains 3;\n", 2);
    for (const char* part : {"system/decomposeParDict line 2", "numberOfSubdomains 3", "2 processes", "mpirun -np 3"}) {
        EXPECT_NE(count.find(part), std::string::npos) << "'" << part << "' not in: " << count;
    }
    const std::string method = errorOf("numberOfSubdomains 2;\nmethod metis;\n", 2);
    for (const char* part : {"line 2", "metis", "rcb", "sfc"}) {
        EXPECT_NE(method.find(part), std::string::npos) << "'" << part << "' not in: " << method;
    }
    EXPECT_NE(errorOf("numberOfSubdomains 2;\nmethods rcb;\n", 2).find("methods"), std::string::npos);
    EXPECT_EQ(errorOf("numberOfSubdomains 2;\nhaloSkin 0.5;\n", 2), "");
    {
        Case c(dir);
        EXPECT_EQ(readDecomposition(c, 2).haloSkin, 0.5);
    }
    const std::string imbalance = errorOf("numberOfSubdomains 2;\nmaxImbalance 0.9;\n", 2);
    for (const char* part : {"line 2", "maxImbalance", "at least 1"}) {
        EXPECT_NE(imbalance.find(part), std::string::npos) << "'" << part << "' not in: " << imbalance;
    }
    const std::string skin = errorOf("numberOfSubdomains 2;\nhaloSkin -1;\n", 2);
    for (const char* part : {"line 2", "haloSkin", "at least 0"}) {
        EXPECT_NE(skin.find(part), std::string::npos) << "'" << part << "' not in: " << skin;
    }
    fs::remove_all(dir);
}

// Without MPI (SPH_WITH_MPI off or Open MPI missing), starting a session says how to get it; the
// serial communicator is all there is.
TEST(Decomposition, WithoutMpiASessionSaysHowToEnableIt)
{
    EXPECT_EQ(Communicator::self().size(), 1);
    if (MpiSession::available()) GTEST_SKIP() << "built with MPI: test/mpi runs under mpirun";
    EXPECT_EQ(Communicator::world().size(), 1);
    int argc = 1;
    char name[] = "sphUnitTests";
    char* args[] = {name, nullptr};
    char** argv = args;
    try {
        MpiSession session(argc, argv);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string what = e.what();
        for (const char* part : {"-parallel", "without MPI", "etc/installDependencies mpi", "SPH_WITH_MPI=ON"}) {
            EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
        }
    }
}
