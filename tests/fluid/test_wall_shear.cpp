// The wall shear stress monitor (core/fluid/WallShear, columns
// wall_shear_<face>_<axis>) in a Couette cell, cases/suspension_couette.yaml
// without its spheres at 16^3: for the exact linear profile it is mu gamma
// on the lower wall and -mu gamma on the upper (the fluid drags each wall
// along its relative motion), 0 across the flow; started from rest (mu / h
// at the impulsive start) the run reaches that to the decay of its slowest
// viscous mode.
#include "core/Simulation.hpp"
#include "core/fluid/WallShear.hpp"
#include "tests/support/CaseFiles.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

using namespace cubefsi;

namespace {

CaseConfig couetteCell() {
    return test::loadCaseFile("suspension_couette.yaml", {"solids=null", "contact=null",
                                                          "mesh.cells_per_cube=4", "time.end=10"});
}

} // namespace

TEST_CASE("Wall shear stress of Couette flow", "[fluid][mpi]") {
    const Comm comm;
    const CaseConfig c = couetteCell();
    const double mu = c.fluid.viscosity; // shear rate 1: walls at -0.5 and +0.5, one apart
    const std::vector<WallShearComponent> components = wallShearComponents(c.boundary, 3);
    // y_lo and y_hi are the walls; x and z their tangential axes.
    REQUIRE(components.size() == 4);
    CHECK(components[0].face == 2);
    CHECK(components[0].axis == 0);
    CHECK(components[1].axis == 2);
    CHECK(components[2].face == 3);
    {
        Simulation sim(c, comm);
        sim.setVelocity([](const Vec3& x) { return Vec3(x[1] - 0.5, 0.0, 0.0); });
        const std::vector<double> tau = sim.wallShear();
        INFO("tau " << tau[0] << " " << tau[1] << " " << tau[2] << " " << tau[3]);
        CHECK(std::abs(tau[0] - mu) < 1e-14);
        CHECK(std::abs(tau[2] + mu) < 1e-14);
        CHECK(std::abs(tau[1]) < 1e-14);
        CHECK(std::abs(tau[3]) < 1e-14);
    }
    {
        Simulation sim(c, comm); // from rest
        const double atStart = sim.wallShear()[0];
        while (!sim.finished()) {
            sim.step();
        }
        const std::vector<double> tau = sim.wallShear();
        if (comm.isRoot()) {
            std::cout << "wall shear at t = 10 from rest: " << tau[0] / mu << ", " << tau[2] / mu
                      << " (mu gamma)\n";
        }
        // Impulsive start: the wall cells at rest against walls at -+0.5.
        CHECK(atStart == Approx(mu / sim.state().grid().dx()).epsilon(1e-12));
        // The slowest mode decays as exp(-pi^2 nu t): 5e-5 of its start at t = 10.
        CHECK(std::abs(tau[0] / mu - 1.0) < 1e-4);
        CHECK(std::abs(tau[2] / mu + 1.0) < 1e-4);
    }
}
