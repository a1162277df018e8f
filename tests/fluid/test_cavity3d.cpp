// 3D lid-driven cube at Re 1000 against Albensoeder & Kuhlmann (2005),
// docs/verification.md F4: lid z = 1 moving in +x. The 64^3 steady-state comparison
// is a validation run ("[.validation]", scripts/validate.sh); the suite runs a
// short 16^3 smoke test that checks the lid drags the flow the right way.
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace cubefsi;

namespace {

CaseConfig cubeCase(int cubes, int n, double end) {
    CaseConfig c;
    c.name = "cavity3d";
    c.domain.dimension = 3;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, cubes};
    c.mesh.cellsPerCube = n;
    c.fluid.viscosity = 0.001;
    c.boundary.faces[5].velocity = {1.0, 0.0, 0.0};
    c.time.end = end;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    return c;
}

// Value of component `comp` on the line through the cube centre along `axis`,
// averaged over the 2 x 2 cells around the line (N even), at every cell.
std::vector<double> centreline(const Simulation& sim, int comp, int axis, const Comm& comm) {
    const auto f = test::gatherCells(sim, sim.state().velocity, comp, comm);
    const CubeGrid& g = sim.state().grid();
    const int n = g.cellsPerCube();
    const int cells = g.globalCells()[0];
    auto at = [&](int gi, int gj, int gk) {
        const int cube = g.id({gi / n, gj / n, gk / n});
        return f[static_cast<std::size_t>(cube) * n * n * n + (gi % n) + n * (gj % n) + n * n * (gk % n)];
    };
    std::vector<double> line(static_cast<std::size_t>(cells));
    const int mid = cells / 2;
    for (int m = 0; m < cells; ++m) {
        double sum = 0.0;
        for (int p = -1; p <= 0; ++p) {
            for (int q = -1; q <= 0; ++q) {
                int idx[3] = {mid + p, mid + q, mid + q};
                idx[axis] = m;
                int other[2];
                int o = 0;
                for (int a = 0; a < 3; ++a) {
                    if (a != axis) {
                        other[o++] = a;
                    }
                }
                idx[other[0]] = mid + p;
                idx[other[1]] = mid + q;
                sum += at(idx[0], idx[1], idx[2]);
            }
        }
        line[static_cast<std::size_t>(m)] = 0.25 * sum;
    }
    return line;
}


} // namespace

TEST_CASE("Lid-driven cube: the lid drags the top fluid in +x, return flow below", "[fluid][mpi]") {
    const Comm comm;
    Simulation sim(cubeCase(2, 8, 1.0), comm);
    while (!sim.finished()) {
        sim.step();
    }
    const std::vector<double> u = centreline(sim, 0, 2, comm); // u(z) at x = y = 0.5
    CHECK(u.back() > 0.2);
    CHECK(*std::min_element(u.begin(), u.end()) < -0.01);
    CHECK(sim.fluid().maxFaceDivergence() < 1e-6);
}

TEST_CASE("Lid-driven cube Re 1000 at 64^3 against Albensoeder & Kuhlmann", "[.validation][cavity3d]") {
    const Comm comm;
    const double end = std::getenv("CUBEFSI_CAVITY3D_END") ? std::atof(std::getenv("CUBEFSI_CAVITY3D_END")) : 30.0;
    Simulation sim(cubeCase(4, 16, end), comm);
    sim.run();
    // Their v(x_AK) along y = z = 0 is our u(z) at x = y = 0.5 (x_AK = 1/2 - z);
    // their u(y_AK) along x = z = 0 is -w(x) at y = z = 0.5 (y_AK = x - 1/2).
    const std::vector<double> uz = centreline(sim, 0, 2, comm);
    const std::vector<double> wx = centreline(sim, 2, 0, comm);
    std::ifstream in(std::string(CUBEFSI_TEST_DATA_DIR) + "/albensoeder_kuhlmann2005_cube_re1000.csv");
    REQUIRE(in);
    std::string line;
    double devU = 0.0;
    double devW = 0.0;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) {
            continue;
        }
        std::stringstream s(line);
        double xak, vak, yak, uak;
        char comma;
        s >> xak >> comma >> vak >> comma >> yak >> comma >> uak;
        devU = std::max(devU, std::abs(test::interpolateCellProfile(uz, 0.0, 1.0, 0.5 - xak) - vak));
        devW = std::max(devW, std::abs(-test::interpolateCellProfile(wx, 0.0, 0.0, yak + 0.5) - uak));
    }
    if (comm.isRoot()) {
        std::cout << "cavity3d Re 1000 64^3 t=" << end << ": max dev u(z) " << devU << ", max dev w(x) " << devW << "\n";
        if (const char* dir = std::getenv("CUBEFSI_REPORT_DIR")) {
            std::ofstream summary(std::string(dir) + "/summary.csv", std::ios::app);
            summary << "cavity3d,Re 1000 64^3 t=" << end << ",max |u - AK|," << devU << "\n"
                    << "cavity3d,Re 1000 64^3 t=" << end << ",max |w - AK|," << devW << "\n";
        }
    }
    CHECK(devU < 0.05);
    CHECK(devW < 0.05);
}
