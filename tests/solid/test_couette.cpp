// Oscillating Couette sandwich (docs/verification.md S1, cases/couette_sandwich.yaml):
// the one FSI case with an exact solution, whose periodic state is checked
// against the benchmark's table here; the suite runs a short start-up check
// of the case. The comparison of long runs with the periodic state is a
// validation run (scripts/validate.py).
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"

#include <catch2/catch.hpp>

#include <complex>
#include <iomanip>
#include <iostream>

using namespace cubefsi;

namespace {

// u(y, t) of the periodic state (V = 1, omega = pi, rho = 1, mu_f = 1, mu_s = 0, G = 5).
double exactCouette(double y, double t) {
    using C = std::complex<double>;
    const double omega = M_PI, G = 5.0, muF = 1.0, Ls = 0.5, Lf = 0.5;
    const C i(0.0, 1.0);
    const C muStar = G / (i * omega);
    const C kf = std::sqrt(i * omega / muF);
    const C ks = std::sqrt(i * omega / muStar);
    const C c = 1.0 / (std::sinh(ks * Ls) * std::cosh(kf * Lf) +
                       (muStar * ks / (muF * kf)) * std::cosh(ks * Ls) * std::sinh(kf * Lf));
    const double sign = y < 0.0 ? -1.0 : 1.0;
    const double yy = std::abs(y);
    C u;
    if (yy <= Ls) {
        u = c * std::sinh(ks * yy);
    } else {
        const C d1 = c * std::sinh(ks * Ls);
        const C d2 = muStar * ks * c * std::cosh(ks * Ls) / (muF * kf);
        u = d1 * std::cosh(kf * (yy - Ls)) + d2 * std::sinh(kf * (yy - Ls));
    }
    return sign * std::imag(u * std::exp(i * omega * t));
}

struct Profile {
    double maxError = 0.0;   // max over cells of |mean_x u - u_exact|
    double maxXSpread = 0.0; // max over rows of (max_x u - min_x u): an x-mode shows here
};

Profile compare(const Simulation& sim, const Comm& comm) {
    const auto u = test::gatherCells(sim, sim.state().velocity, 0, comm);
    const CubeGrid& g = sim.state().grid();
    const int n = g.cellsPerCube();
    const int rows = g.globalCells()[1];
    const double h = g.dx();
    Profile p;
    for (int gj = 0; gj < rows; ++gj) {
        const int cube = gj / n;
        double lo = 1e300, hi = -1e300, sum = 0.0;
        for (int i = 0; i < n; ++i) {
            const double v = u[static_cast<std::size_t>(cube * n * n + i + n * (gj % n))];
            lo = std::min(lo, v);
            hi = std::max(hi, v);
            sum += v;
        }
        const double y = -1.0 + (gj + 0.5) * h;
        p.maxError = std::max(p.maxError, std::abs(sum / n - exactCouette(y, sim.state().time)));
        p.maxXSpread = std::max(p.maxXSpread, hi - lo);
    }
    return p;
}

} // namespace

TEST_CASE("The exact Couette solution reproduces the benchmark table", "[solid]") {
    CHECK(exactCouette(0.3, 0.0) == Approx(0.26955).margin(1e-5));
    CHECK(exactCouette(0.8, 0.0) == Approx(0.09559).margin(1e-5));
    CHECK(exactCouette(0.5, 0.8) == Approx(-0.03306).margin(1e-5));
    CHECK(exactCouette(1.0, 0.8) == Approx(0.58779).margin(1e-5));
    CHECK(exactCouette(-0.6, 0.8) == Approx(-0.13551).margin(1e-5));
}

TEST_CASE("Couette sandwich starts up stably with the slab in place", "[solid][mpi]") {
    const Comm comm;
    // h = 1/32 to t = 0.5.
    Simulation sim(test::loadCaseFile("couette_sandwich.yaml", {"time.end=0.5"}), comm);
    while (!sim.finished()) {
        sim.step();
    }
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Profile p = compare(sim, comm);
    if (comm.isRoot()) {
        std::cout << std::setprecision(10) << "couette start-up t=0.5: det F - 1 in ["
                  << d.detFMin - 1.0 << ", " << d.detFMax - 1.0 << "], x-spread " << p.maxXSpread
                  << "\n";
    }
    // The slab shears (det F = 1 exactly) and stays uniform in x: at 1-4
    // ranks det F - 1 within [-1.4e-15, 2.2e-15], x-spread 1.9e-10.
    CHECK(d.detFMin > 1.0 - 1e-14);
    CHECK(d.detFMax < 1.0 + 1e-14);
    CHECK(p.maxXSpread < 4e-10);
}
