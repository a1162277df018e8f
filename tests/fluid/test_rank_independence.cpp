// The same flow on 1, 2, 3, 4 ranks: after 20 steps every cell value equals
// the serial answer, recomputed on a communicator holding rank 0 alone.
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace cubefsi;

namespace {

CaseConfig cavityCase() {
    CaseConfig c;
    c.name = "cavity_rank_test";
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {4, 4, 1};
    c.mesh.cellsPerCube = 8;
    c.fluid.viscosity = 0.01;
    c.boundary.faces[3].velocity = {1.0, 0.0, 0.0};
    c.time.end = 1.0;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    c.time.maxSteps = 20;
    return c;
}

double maxRelativeDifference(const std::vector<double>& a, const std::vector<double>& b) {
    double scale = 0.0;
    double diff = 0.0;
    for (std::size_t n = 0; n < a.size(); ++n) {
        scale = std::max(scale, std::abs(a[n]));
        diff = std::max(diff, std::abs(a[n] - b[n]));
    }
    return scale > 0.0 ? diff / scale : diff;
}

} // namespace

TEST_CASE("Lid cavity fields after 20 steps do not depend on the rank count", "[fluid][mpi]") {
    const Comm world;
    const CaseConfig c = cavityCase();
    Simulation parallel(c, world);
    while (!parallel.finished()) {
        parallel.step();
    }
    const auto u = test::gatherCells(parallel, parallel.state().velocity, 0, world);
    const auto v = test::gatherCells(parallel, parallel.state().velocity, 1, world);
    const auto p = test::gatherCells(parallel, parallel.state().pressure, 0, world);

    // The serial run, on a communicator of rank 0 alone.
    MPI_Comm self;
    MPI_Comm_split(world.raw(), world.rank() == 0 ? 0 : MPI_UNDEFINED, 0, &self);
    int ok = 1;
    if (world.rank() == 0) {
        const Comm one(self);
        Simulation serial(c, one);
        while (!serial.finished()) {
            serial.step();
        }
        const auto us = test::gatherCells(serial, serial.state().velocity, 0, one);
        const auto vs = test::gatherCells(serial, serial.state().velocity, 1, one);
        const auto ps = test::gatherCells(serial, serial.state().pressure, 0, one);
        const double du = maxRelativeDifference(u, us);
        const double dv = maxRelativeDifference(v, vs);
        const double dp = maxRelativeDifference(p, ps);
        INFO("relative differences u " << du << " v " << dv << " p " << dp);
        CHECK(du <= 1e-12);
        CHECK(dv <= 1e-12);
        CHECK(dp <= 1e-12);
        ok = du <= 1e-12 && dv <= 1e-12 && dp <= 1e-12;
        MPI_Comm_free(&self);
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, world.raw());
    CHECK(ok == 1);
}
