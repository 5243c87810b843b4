// A -parallel run's output opens as one data set (issue #16): the solvers' own run (runFlow, on
// the processes of mpirun) of a small collapsing column writes, at every output time, one piece a
// process and a .pvtp; the fluid.pvd series lists the .pvtp files, and VTK's own
// vtkXMLPPolyDataReader reads each as every fluid particle exactly once (by id), with the
// solver's fields and the owner of each particle.
#include "sph/case/Case.hpp"
#include "sph/io/ParticleIO.hpp"
#include "sph/parallel/Communicator.hpp"
#include "sph/particles/ParticleGenerator.hpp"
#include "sph/physics/FlowRun.hpp"

#include <gtest/gtest.h>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include <unistd.h>

using namespace sph;
namespace fs = std::filesystem;

TEST(MpiRunOutput, TheSeriesOpensAsOneDataSetInVtk)
{
    const Communicator& comm = Communicator::world();
    const long long pid = comm.max(Real(comm.master() ? ::getpid() : 0));
    const fs::path dir = fs::temp_directory_path() / ("sphMpiRunOutput" + std::to_string(pid));
    std::size_t nFluid = 0;
    // The case, written by the master; a failure there fails every process (none waits).
    std::string setUp;
    if (comm.master()) {
        try {
            fs::remove_all(dir);
            fs::create_directories(dir / "system");
            fs::create_directories(dir / "constant");
            std::ofstream(dir / "system" / "controlDict") << "endTime 0.02; writeInterval 0.01;\n";
            std::ofstream(dir / "system" / "sphSchemes")
                << "kernel { type cubicSpline; hOverDx 1.3; }\ncorrection { type none; }\n"
                   "densityDiffusion { type riemann; }\nartificialViscosity { alpha 0.02; }\n";
            std::ofstream(dir / "system" / "particleDict")
                << "dimension 2; dx 0.02;\n"
                << "fluid { blocks ( { min (0 0); max (0.4 0.4); } ); pressure hydrostatic; freeSurface 0.4; }\n"
                << "walls ( { type box; min (0 0); max (1.0 0.6); layers 3; open (top); } );\n";
            std::ofstream(dir / "constant" / "physicalProperties")
                << "rho0 1000; mu 0.001; equationOfState { type tait; c0 20; gamma 7; }\n";
            std::ofstream(dir / "constant" / "g") << "value (0 -9.81);\n";
            Case c(dir);
            FluidSystem<2> s;
            s.gravity = Vec<2>(0.0, -9.81);
            generateParticles<2>(c.dict("system/particleDict"), c.dict("constant/physicalProperties"), s);
            fs::create_directories(dir / "0");
            writeVtp(dir / "0" / "fluid.vtp", s.fluid, 0.0);
            writeVtp(dir / "0" / "wall.vtp", s.wall, 0.0);
            nFluid = s.fluid.size();
        } catch (const std::exception& e) {
            setUp = e.what();
        }
    }
    ASSERT_EQ(comm.max(Real(!setUp.empty())), 0.0) << "the case: " << setUp;
    comm.barrier();
    {
        Case c(dir);
        const RunSummary run = runFlow<2>(c, "testMpiRunOutput");
        EXPECT_GT(run.steps, 10);
    }
    // The checks on the master, in a function of their own: a failed ASSERT returns from it, not
    // from the test, so the processes still meet at the barrier below.
    auto check = [&] {
        std::ifstream pvd(dir / "fluid.pvd");
        std::stringstream text;
        text << pvd.rdbuf();
        const std::string series = text.str();
        const std::regex entry("file=\"([^\"]+)\"");
        std::vector<std::string> files;
        for (auto it = std::sregex_iterator(series.begin(), series.end(), entry); it != std::sregex_iterator(); ++it) {
            files.push_back((*it)[1]);
        }
        ASSERT_EQ(files.size(), 2u) << "0.01 and 0.02 in:\n" << series;
        for (std::size_t k = 0; k < files.size(); ++k) {
            ASSERT_EQ(fs::path(files[k]).extension(), ".pvtp") << files[k];
            vtkNew<vtkXMLPPolyDataReader> reader;
            reader->SetFileName((dir / files[k]).string().c_str());
            reader->Update();
            vtkPolyData* poly = reader->GetOutput();
            ASSERT_EQ(poly->GetNumberOfPoints(), vtkIdType(nFluid)) << files[k];
            vtkPointData* pd = poly->GetPointData();
            for (const char* name : {"velocity", "density", "pressure", "acceleration", "id", "owner"}) {
                ASSERT_NE(pd->GetArray(name), nullptr) << name << " in " << files[k];
            }
            std::set<long long> ids;
            std::set<int> owners;
            for (vtkIdType i = 0; i < poly->GetNumberOfPoints(); ++i) {
                ids.insert((long long)pd->GetArray("id")->GetTuple1(i));
                owners.insert(int(pd->GetArray("owner")->GetTuple1(i)));
            }
            EXPECT_EQ(ids.size(), nFluid) << "every fluid particle once in " << files[k];
            EXPECT_EQ(owners.size(), std::size_t(comm.size())) << "every process owns some fluid in " << files[k];
            EXPECT_EQ(*owners.begin(), 0);
            EXPECT_EQ(*owners.rbegin(), comm.size() - 1);
        }
    };
    if (comm.master()) check();
    comm.barrier();
    if (comm.master()) fs::remove_all(dir);
}
