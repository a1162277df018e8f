// 2D lid-driven cavity against Ghia, Ghia & Shin (1982), docs/verification.md F3:
// a short 32^2 Re 100 regression of cases/cavity2d_re100.yaml. The full
// validations (64^2 Re 100, 128^2 Re 1000, to steady state) run the case
// files in scripts/validate.py.
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <cmath>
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

// cases/cavity2d_re100.yaml with n^2 cells per cube, to t = end.
CavityResult runCavity(int n, double end, const Comm& comm) {
    const CaseConfig c =
        test::loadCaseFile("cavity2d_re100.yaml", {"mesh.cells_per_cube=" + std::to_string(n),
                                                   test::setting("time.end", end)});
    const int cubes = c.mesh.cubes[0];
    const int ghiaColumn = 1; // Re 100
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
    std::vector<double> uMid(static_cast<std::size_t>(cells)),
        vMid(static_cast<std::size_t>(cells));
    for (int m = 0; m < cells; ++m) {
        uMid[static_cast<std::size_t>(m)] = 0.5 * (at(u, cells / 2 - 1, m) + at(u, cells / 2, m));
        vMid[static_cast<std::size_t>(m)] = 0.5 * (at(v, m, cells / 2 - 1) + at(v, m, cells / 2));
    }
    const Profile gu = readGhia("ghia1982_u_vertical_centreline.csv", ghiaColumn);
    const Profile gv = readGhia("ghia1982_v_horizontal_centreline.csv", ghiaColumn);
    CavityResult r;
    for (std::size_t m = 0; m < gu.position.size(); ++m) {
        r.maxDevU = std::max(
            r.maxDevU,
            std::abs(test::interpolateCellProfile(uMid, 0.0, 1.0, gu.position[m]) - gu.value[m]));
    }
    for (std::size_t m = 0; m < gv.position.size(); ++m) {
        r.maxDevV = std::max(
            r.maxDevV,
            std::abs(test::interpolateCellProfile(vMid, 0.0, 0.0, gv.position[m]) - gv.value[m]));
    }
    if (comm.isRoot()) {
        std::cout << "cavity Re 100 " << cells << "^2 t=" << end << ": max |u - Ghia| " << r.maxDevU
                  << ", max |v - Ghia| " << r.maxDevV << ", max |div U_f| over steps "
                  << worstDivergence << "\n";
    }
    return r;
}

} // namespace

TEST_CASE("Lid cavity Re 100 at 32^2 follows Ghia (regression)", "[fluid][mpi][lid_cavity]") {
    const CavityResult r = runCavity(8, 12.0, Comm());
    // Bounds of the largest deviation from Ghia's points at t = 12, measured
    // 0.0046 (u) and 0.0087 (v) at 1 and 3 ranks.
    CHECK(r.maxDevU < 0.01);
    CHECK(r.maxDevV < 0.018);
}
