// ParaView output: a soft disc in the cavity writes snapshots; the XDMF
// reference library (libXdmf, what ParaView's XDMF3 reader is built on) reads
// fields.xmf and particles.xmf as a consumer would, dereferences the HDF5
// data sets, and the values equal the in-memory state at every snapshot.
// Runs at 1-4 ranks (each rank writes its own cubes' blocks).
#include "io/SnapshotWriter.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/ParticleTestUtil.hpp"

#include <XdmfAttribute.hpp>
#include <XdmfDomain.hpp>
#include <XdmfGeometry.hpp>
#include <XdmfGridCollection.hpp>
#include <XdmfReader.hpp>
#include <XdmfRegularGrid.hpp>
#include <XdmfTime.hpp>
#include <XdmfTopology.hpp>
#include <XdmfUnstructuredGrid.hpp>

#include <catch2/catch.hpp>

#include <filesystem>
#include <map>

using namespace cubefsi;

namespace {

// cases/soft_disc_cavity.yaml on 32^2 cells to t = 0.1, writing into `dir`.
CaseConfig discCase(const std::string& dir) {
    CaseConfig c =
        test::loadCaseFile("soft_disc_cavity.yaml", {"mesh.cells_per_cube=8", "time.end=0.1"});
    c.name = "snapshot_test";
    c.output.directory = dir;
    c.output.everyTime = 0.0;
    c.output.everySteps = 2; // several snapshots in the few steps to t = 0.1
    c.output.fields = {"velocity",      "pressure",    "volume_fraction",
                       "reference_map", "deformation", "particles"};
    return c;
}

// Particle positions by id, gathered on every rank.
std::map<long long, Vec3> particlePositions(const Simulation& sim, const Comm& comm) {
    std::vector<double> mine;
    test::forEachParticle(sim.state().particles, [&](const ParticleSet& set, std::size_t p) {
        mine.insert(mine.end(),
                    {static_cast<double>(set.ids()[p]), set.x(0)[p], set.x(1)[p], set.x(2)[p]});
    });
    const std::vector<double> all = test::allGatherv(mine, MPI_DOUBLE, comm);
    std::map<long long, Vec3> out;
    for (std::size_t n = 0; n + 3 < all.size(); n += 4) {
        out[static_cast<long long>(all[n])] = Vec3(all[n + 1], all[n + 2], all[n + 3]);
    }
    return out;
}

struct Expected {
    double time;
    std::vector<double> pressure, u, v, phi;
    std::map<long long, Vec3> particles;
};

// Cell (global gi, gj) of the gathered arrays (cube order, then cell order).
double cellValue(const std::vector<double>& cubeOrder, const CubeGrid& g, int gi, int gj) {
    const int n = g.cellsPerCube();
    const int cube = g.id(Int3{gi / n, gj / n, 0});
    return cubeOrder[static_cast<std::size_t>(cube * n * n + (gi % n) + n * (gj % n))];
}

} // namespace

TEST_CASE("Snapshots are read back by the XDMF library with the in-memory values", "[io][mpi]") {
    const Comm comm;
    const std::string dir = (std::filesystem::temp_directory_path() /
                             ("cubefsi_snapshots_np" + std::to_string(comm.size())))
                                .string();
    if (comm.isRoot()) {
        std::filesystem::remove_all(dir);
    }
    comm.barrier();
    const CaseConfig c = discCase(dir);
    Simulation sim(c, comm);
    SnapshotWriter writer(c, comm);
    std::vector<Expected> expected;
    auto snapshot = [&]() {
        writer.write(sim);
        Expected e;
        e.time = sim.state().time;
        e.pressure = test::gatherCells(sim, sim.state().pressure, 0, comm);
        e.u = test::gatherCells(sim, sim.state().velocity, 0, comm);
        e.v = test::gatherCells(sim, sim.state().velocity, 1, comm);
        e.phi = test::gatherCells(sim, sim.state().volumeFraction, 0, comm);
        e.particles = particlePositions(sim, comm);
        expected.push_back(e);
    };
    REQUIRE(writer.due(sim.state()));
    snapshot();
    while (!sim.finished()) {
        sim.step();
        if (writer.due(sim.state(), sim.finished())) {
            snapshot();
        }
    }
    REQUIRE(expected.size() >= 3);
    comm.barrier();
    if (!comm.isRoot()) {
        return;
    }
    const CubeGrid& g = sim.state().grid();
    const int nx = g.globalCells()[0];
    const int ny = g.globalCells()[1];

    shared_ptr<XdmfReader> reader = XdmfReader::New();
    shared_ptr<XdmfDomain> fields =
        shared_dynamic_cast<XdmfDomain>(reader->read(writer.fieldsXdmfPath()));
    REQUIRE(fields);
    REQUIRE(fields->getNumberGridCollections() == 1);
    shared_ptr<XdmfGridCollection> series = fields->getGridCollection(0);
    CHECK(series->getType() == XdmfGridCollectionType::Temporal());
    REQUIRE(series->getNumberRegularGrids() == expected.size());
    for (unsigned s = 0; s < expected.size(); ++s) {
        const Expected& e = expected[s];
        shared_ptr<XdmfRegularGrid> grid = series->getRegularGrid(s);
        CHECK(grid->getTime()->getValue() == Approx(e.time).epsilon(1e-15));
        // Nodes, slowest axis first: a 2D case is one layer of cells, z in [-h, 0].
        shared_ptr<XdmfArray> dims = grid->getDimensions();
        REQUIRE(dims->getSize() == 3);
        CHECK(dims->getValue<unsigned>(0) == 2u);
        CHECK(dims->getValue<unsigned>(1) == static_cast<unsigned>(ny + 1));
        CHECK(dims->getValue<unsigned>(2) == static_cast<unsigned>(nx + 1));
        for (unsigned a = 0; a < 3; ++a) {
            CHECK(grid->getBrickSize()->getValue<double>(a) == g.dx());
        }
        CHECK(grid->getOrigin()->getValue<double>(0) == -g.dx());
        CHECK(grid->getOrigin()->getValue<double>(1) == 0.0);
        CHECK(grid->getOrigin()->getValue<double>(2) == 0.0);
        for (const char* name :
             {"velocity", "pressure", "volume_fraction", "reference_map", "deformation"}) {
            INFO("attribute " << name);
            CHECK(grid->getAttribute(name) != nullptr);
        }
        shared_ptr<XdmfAttribute> p = grid->getAttribute("pressure");
        shared_ptr<XdmfAttribute> u = grid->getAttribute("velocity");
        shared_ptr<XdmfAttribute> phi = grid->getAttribute("volume_fraction");
        CHECK(p->getCenter() == XdmfAttributeCenter::Cell());
        CHECK(u->getType() == XdmfAttributeType::Vector());
        p->read();
        u->read();
        phi->read();
        REQUIRE(p->getSize() == static_cast<unsigned>(nx * ny));
        REQUIRE(u->getSize() == static_cast<unsigned>(3 * nx * ny));
        double worst = 0.0;
        for (int gj = 0; gj < ny; ++gj) {
            for (int gi = 0; gi < nx; ++gi) {
                const unsigned at = static_cast<unsigned>(gi + nx * gj);
                worst = std::max(
                    worst, std::abs(p->getValue<double>(at) - cellValue(e.pressure, g, gi, gj)));
                worst = std::max(worst,
                                 std::abs(u->getValue<double>(3 * at) - cellValue(e.u, g, gi, gj)));
                worst = std::max(
                    worst, std::abs(u->getValue<double>(3 * at + 1) - cellValue(e.v, g, gi, gj)));
                worst = std::max(worst,
                                 std::abs(phi->getValue<double>(at) - cellValue(e.phi, g, gi, gj)));
            }
        }
        CHECK(worst == 0.0);
    }

    shared_ptr<XdmfDomain> particles =
        shared_dynamic_cast<XdmfDomain>(reader->read(writer.particlesXdmfPath()));
    REQUIRE(particles);
    shared_ptr<XdmfGridCollection> pseries = particles->getGridCollection(0);
    REQUIRE(pseries->getNumberUnstructuredGrids() == expected.size());
    for (unsigned s = 0; s < expected.size(); ++s) {
        const Expected& e = expected[s];
        shared_ptr<XdmfUnstructuredGrid> grid = pseries->getUnstructuredGrid(s);
        CHECK(grid->getTime()->getValue() == Approx(e.time).epsilon(1e-15));
        shared_ptr<XdmfGeometry> geometry = grid->getGeometry();
        geometry->read();
        REQUIRE(geometry->getNumberPoints() == e.particles.size());
        shared_ptr<XdmfAttribute> ids = grid->getAttribute("id");
        REQUIRE(ids != nullptr);
        ids->read();
        for (const char* name : {"reference_map", "det_F", "sigma", "body"}) {
            INFO("particle attribute " << name);
            CHECK(grid->getAttribute(name) != nullptr);
        }
        shared_ptr<XdmfAttribute> sigma = grid->getAttribute("sigma");
        CHECK(sigma->getType() == XdmfAttributeType::Tensor());
        sigma->read();
        CHECK(sigma->getSize() == 9 * geometry->getNumberPoints());
        // One polyvertex cell per particle, else ParaView draws nothing.
        shared_ptr<XdmfTopology> topology = grid->getTopology();
        topology->read();
        CHECK(topology->getNumberElements() == geometry->getNumberPoints());
        double worst = 0.0;
        for (unsigned n = 0; n < geometry->getNumberPoints(); ++n) {
            const auto it = e.particles.find(ids->getValue<long long>(n));
            REQUIRE(it != e.particles.end());
            for (int a = 0; a < 3; ++a) {
                worst = std::max(worst,
                                 std::abs(geometry->getValue<double>(3 * n + a) - it->second[a]));
            }
        }
        CHECK(worst == 0.0);
    }
}
