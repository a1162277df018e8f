// 2D lid-driven cavity against Ghia, Ghia & Shin (1982), docs/verification.md F3.
// "[cavity]" runs a short 32^2 Re 100 regression in the suite; the full
// validations (64^2 Re 100, 128^2 Re 1000, to steady state) carry the hidden
// tag "[.validation]" and are run by scripts/validate.sh.
#include "tests/support/FluidCases.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

using namespace cubefsi;

namespace {

struct Profile {
    std::vector<double> position;
    std::vector<double> value;
};

// Column 1 (Re 100) or 2 (Re 1000) of a Ghia table.
Profile readGhia(const std::string& file, int column) {
    std::ifstream in(std::string(CUBEFSI_TEST_DATA_DIR) + "/" + file);
    REQUIRE(in);
    Profile p;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || std::isalpha(static_cast<unsigned char>(line[0]))) {
            continue;
        }
        std::stringstream s(line);
        std::string cell;
        std::vector<double> row;
        while (std::getline(s, cell, ',')) {
            row.push_back(std::stod(cell));
        }
        p.position.push_back(row[0]);
        p.value.push_back(row[static_cast<std::size_t>(column)]);
    }
    return p;
}


struct CavityResult {
    double maxDevU = 0.0;
    double maxDevV = 0.0;
};

CavityResult runCavity(int cubes, int n, double re, double end, int ghiaColumn, const Comm& comm) {
    CaseConfig c;
    c.name = "cavity";
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, 1};
    c.mesh.cellsPerCube = n;
    c.fluid.viscosity = 1.0 / re;
    c.boundary.faces[3].velocity = {1.0, 0.0, 0.0};
    c.time.end = end;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    Simulation sim(c, comm);
    double worstDivergence = 0.0;
    while (!sim.finished()) {
        sim.step();
        worstDivergence = std::max(worstDivergence, sim.maxDivergence());
    }
    // The projection leaves div U_f = dt (rhs - A dp) in every cell: in units
    // of the lid speed over the cavity size (both 1), at most 10 x the
    // solver tolerance, at every step.
    CHECK(worstDivergence <= 10.0 * c.poisson.tolerance);
    const int cells = cubes * n;
    const auto u = test::gatherCells(sim, sim.state().velocity, 0, comm);
    const auto v = test::gatherCells(sim, sim.state().velocity, 1, comm);
    // Global (i, j) -> value; the centreline x = 0.5 lies between two columns.
    auto at = [&](const std::vector<double>& f, int gi, int gj) {
        const int cube = (gi / n) + cubes * (gj / n);
        return f[static_cast<std::size_t>(cube * n * n + (gi % n) + n * (gj % n))];
    };
    std::vector<double> uMid(static_cast<std::size_t>(cells)), vMid(static_cast<std::size_t>(cells));
    for (int m = 0; m < cells; ++m) {
        uMid[static_cast<std::size_t>(m)] = 0.5 * (at(u, cells / 2 - 1, m) + at(u, cells / 2, m));
        vMid[static_cast<std::size_t>(m)] = 0.5 * (at(v, m, cells / 2 - 1) + at(v, m, cells / 2));
    }
    const Profile gu = readGhia("ghia1982_u_vertical_centreline.csv", ghiaColumn);
    const Profile gv = readGhia("ghia1982_v_horizontal_centreline.csv", ghiaColumn);
    CavityResult r;
    for (std::size_t m = 0; m < gu.position.size(); ++m) {
        r.maxDevU = std::max(r.maxDevU, std::abs(test::interpolateCellProfile(uMid, 0.0, 1.0, gu.position[m]) - gu.value[m]));
    }
    for (std::size_t m = 0; m < gv.position.size(); ++m) {
        r.maxDevV = std::max(r.maxDevV, std::abs(test::interpolateCellProfile(vMid, 0.0, 0.0, gv.position[m]) - gv.value[m]));
    }
    // Validation runs leave their profiles for scripts/validate.sh to plot.
    if (const char* dir = std::getenv("CUBEFSI_REPORT_DIR"); dir != nullptr && comm.isRoot()) {
        std::ofstream csv(std::string(dir) + "/cavity_re" + std::to_string(static_cast<int>(re)) + "_" +
                          std::to_string(cells) + ".csv");
        csv << "# cubefsi lid cavity Re " << re << " " << cells << "^2, t = " << end
            << "; centreline profiles at cell centres\ncoordinate,u_x0.5,v_y0.5\n";
        csv.precision(10);
        for (int m = 0; m < cells; ++m) {
            csv << (m + 0.5) / cells << "," << uMid[static_cast<std::size_t>(m)] << "," << vMid[static_cast<std::size_t>(m)] << "\n";
        }
        std::ofstream summary(std::string(dir) + "/summary.csv", std::ios::app);
        summary << "cavity2d,Re " << re << " " << cells << "^2,max |u - Ghia|," << r.maxDevU << "\n"
                << "cavity2d,Re " << re << " " << cells << "^2,max |v - Ghia|," << r.maxDevV << "\n";
    }
    if (comm.isRoot()) {
        std::cout << "cavity Re " << re << " " << cells << "^2 t=" << end << ": max |u - Ghia| " << r.maxDevU
                  << ", max |v - Ghia| " << r.maxDevV << "\n";
    }
    return r;
}

} // namespace

TEST_CASE("Lid cavity Re 100 at 32^2 follows Ghia (regression)", "[fluid][mpi][cavity]") {
    const CavityResult r = runCavity(4, 8, 100.0, 12.0, 1, Comm());
    CHECK(r.maxDevU < 0.04);
    CHECK(r.maxDevV < 0.04);
}

TEST_CASE("Lid cavity Re 100 at 64^2 within 0.01 of Ghia", "[.validation][cavity100]") {
    const CavityResult r = runCavity(4, 16, 100.0, 20.0, 1, Comm());
    CHECK(r.maxDevU <= 0.01);
    CHECK(r.maxDevV <= 0.01);
}

TEST_CASE("Lid cavity Re 1000 at 128^2 within 0.02 of Ghia", "[.validation][cavity1000]") {
    const CavityResult r = runCavity(4, 32, 1000.0, 50.0, 2, Comm());
    CHECK(r.maxDevU <= 0.02);
    CHECK(r.maxDevV <= 0.02);
}
