// 3D lid-driven cube at Re 1000 (cases/cavity3d_re1000.yaml, docs/verification.md
// F4: lid z = 1 moving in +x): a short 16^3 smoke test that checks the lid
// drags the flow the right way. The steady-state comparison with Albensoeder
// & Kuhlmann (2005) runs the case file in scripts/validate.py.
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace cubefsi;

namespace {

// Value of component `comp` on the line through the cube centre along `axis`,
// averaged over the 2 x 2 cells around the line (N even), at every cell.
std::vector<double> centreline(const Simulation& sim, int comp, int axis, const Comm& comm) {
    const auto f = test::gatherCells(sim, sim.state().velocity, comp, comm);
    const CubeGrid& g = sim.state().grid();
    const int n = g.cellsPerCube();
    const int cells = g.globalCells()[0];
    auto at = [&](int gi, int gj, int gk) {
        const int cube = g.id({gi / n, gj / n, gk / n});
        return f[static_cast<std::size_t>(cube) * n * n * n + (gi % n) + n * (gj % n) +
                 n * n * (gk % n)];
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
    // 2^3 cubes of 8^3 cells to t = 1.
    Simulation sim(test::loadCaseFile("cavity3d_re1000.yaml", {"mesh.cubes=[2,2,2]", "time.end=1"}),
                   comm);
    while (!sim.finished()) {
        sim.step();
    }
    const std::vector<double> u = centreline(sim, 0, 2, comm); // u(z) at x = y = 0.5
    const double divergence = sim.fluid().maxFaceDivergence();
    if (comm.isRoot()) {
        std::cout << "cavity3d 16^3 t=1: u(z) top cell " << u.back() << ", min "
                  << *std::min_element(u.begin(), u.end()) << ", max |div U_f| " << divergence
                  << "\n";
    }
    // Measured at 1-4 ranks: u 0.311 in the top cell and -0.0432 at the
    // strongest return flow; max |div U_f| 1.4e-11 after the last projection.
    CHECK(u.back() > 0.2);
    CHECK(*std::min_element(u.begin(), u.end()) < -0.02);
    CHECK(divergence < 3e-11);
}
