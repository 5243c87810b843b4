#pragma once
// Shared by the parallel-output tests on one process (testParallelIO.cpp) and under mpirun
// (test/mpi/testMpiParallelIO.cpp): a particle set with extra fields, and the checks that VTK's
// parallel PolyData reader sees every piece's particles and arrays.
#include "sph/io/ParallelIO.hpp"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPPolyDataReader.h>

#include <filesystem>
#include <map>
#include <random>

namespace parallelIOCheck {

using sph::Index;
using sph::ParticleSet;
using sph::Real;

// n particles with ids from 1000 * (piece + 1), random values, an extra scalar, vector and integer.
template <int Dim>
ParticleSet<Dim> randomSet(std::size_t n, int piece)
{
    std::mt19937 rng(unsigned(17 + piece));
    std::uniform_real_distribution<Real> u(-1, 1);
    ParticleSet<Dim> s;
    s.resize(n);
    // The named fields exist in an empty set too, as a solver's do: an empty piece then has
    // every array (with no tuples), which VTK's parallel reader expects.
    s.scalar("kernelSum");
    s.vector("acceleration");
    s.integer("fallbackLevel");
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < Dim; ++d) {
            s.position[i][d] = u(rng);
            s.velocity[i][d] = u(rng);
        }
        s.mass[i] = 1 + u(rng);
        s.density[i] = 1000 + u(rng);
        s.pressure[i] = 100 * u(rng);
        s.volume[i] = s.mass[i] / s.density[i];
        s.h[i] = 0.01;
        s.id[i] = Index(1000 * (piece + 1) + int(i));
        s.scalar("kernelSum")[i] = u(rng);
        s.vector("acceleration")[i].setConstant(u(rng));
        s.integer("fallbackLevel")[i] = int(i % 3);
    }
    return s;
}

template <int Dim>
void expectSameBits(const ParticleSet<Dim>& a, const ParticleSet<Dim>& b)
{
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(a.position[i], b.position[i]);
        ASSERT_EQ(a.velocity[i], b.velocity[i]);
        ASSERT_EQ(a.density[i], b.density[i]);
        ASSERT_EQ(a.id[i], b.id[i]);
        ASSERT_EQ(a.scalar("kernelSum")[i], b.scalar("kernelSum")[i]);
        ASSERT_EQ(a.vector("acceleration")[i], b.vector("acceleration")[i]);
        ASSERT_EQ(a.integer("fallbackLevel")[i], b.integer("fallbackLevel")[i]);
    }
}

// VTK's vtkXMLPPolyDataReader on the summary: every particle of the pieces once (by id), with its
// density and position, and the arrays of the set.
template <int Dim>
void expectVtkReadsAll(const std::filesystem::path& pvtp, const std::vector<ParticleSet<Dim>>& pieces)
{
    vtkNew<vtkXMLPPolyDataReader> reader;
    reader->SetFileName(pvtp.string().c_str());
    reader->Update();
    vtkPolyData* poly = reader->GetOutput();
    std::map<long long, std::pair<const ParticleSet<Dim>*, std::size_t>> expected;
    for (const auto& p : pieces) {
        for (std::size_t i = 0; i < p.size(); ++i) expected[(long long)p.id[i]] = {&p, i};
    }
    ASSERT_EQ(poly->GetNumberOfPoints(), vtkIdType(expected.size()));
    vtkPointData* pd = poly->GetPointData();
    for (const char* name : {"velocity", "density", "mass", "kernelSum", "acceleration", "fallbackLevel", "id"}) {
        ASSERT_NE(pd->GetArray(name), nullptr) << name;
    }
    vtkDataArray* id = pd->GetArray("id");
    vtkDataArray* rho = pd->GetArray("density");
    for (vtkIdType k = 0; k < poly->GetNumberOfPoints(); ++k) {
        const auto it = expected.find((long long)id->GetTuple1(k));
        ASSERT_NE(it, expected.end()) << "id " << id->GetTuple1(k);
        const auto& [set, i] = it->second;
        EXPECT_EQ(rho->GetTuple1(k), set->density[i]);
        double x[3];
        poly->GetPoint(k, x);
        for (int d = 0; d < Dim; ++d) EXPECT_EQ(x[d], set->position[i][d]);
        expected.erase(it);
    }
    EXPECT_TRUE(expected.empty());
}

} // namespace parallelIOCheck
