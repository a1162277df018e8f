// Oscillating Couette sandwich (docs/verification.md S1): the one FSI case with an
// exact solution. "[couette]" (validation, scripts/validate.sh) runs h = 1/32
// and 1/64 to t = 16 and 16.8 and compares u(y) at phases 0 and 0.8 with the
// exact periodic solution; the suite runs a short start-up check.
#include "core/fluid/ExactSolutions.hpp"
#include "core/TimeStepControl.hpp"
#include "tests/support/FluidCases.hpp"
#include "tests/support/SolidCases.hpp"

#include <catch2/catch.hpp>

#include <complex>
#include <cstdlib>
#include <fstream>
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

CaseConfig couetteCase(int cellsPerCube, int cubesY) {
    CaseConfig c;
    c.domain.dimension = 2;
    c.domain.lo = {0.0, -1.0, 0.0};
    c.domain.hi = {0.25, 1.0, 1.0};
    c.mesh.cubes = {1, cubesY, 1};
    c.mesh.cellsPerCube = cellsPerCube;
    c.fluid.viscosity = 1.0;
    c.boundary.faces[0].type = c.boundary.faces[1].type = FaceType::Periodic;
    c.boundary.faces[2].velocity = {-1.0, 0.0, 0.0};
    c.boundary.faces[3].velocity = {1.0, 0.0, 0.0};
    c.boundary.faces[2].oscillation = c.boundary.faces[3].oscillation = M_PI;
    SolidConfig slab;
    slab.name = "slab";
    slab.shape.kind = ShapeKind::Slab;
    slab.shape.axis = 1;
    slab.shape.from = -0.5;
    slab.shape.to = 0.5;
    slab.material.density = 1.0;
    slab.material.shearModulus = 5.0;
    slab.material.viscosity = 0.0;
    slab.particlesPerCell = {2, 2, 1};
    c.solids.push_back(slab);
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.9;
    return test::withStudySwitches(c);
}

struct Profile {
    double maxError = 0.0;  // max over cells of |mean_x u - u_exact|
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

void runTo(Simulation& sim, double t) {
    CaseConfig c = sim.config();
    while (sim.state().time < t - 1e-12) {
        const double dtMax = t - sim.state().time;
        const double dt = std::min(nextTimeStep(sim.state(), c, Comm(), sim.solid()->maxWaveSpeed()), dtMax);
        sim.step(dt);
    }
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
    CaseConfig c = couetteCase(8, 8);
    c.time.end = 0.5;
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    const SolidDiagnostics d = sim.solid()->diagnostics();
    CHECK(d.detFMin > 0.99);
    CHECK(d.detFMax < 1.01);
    CHECK(compare(sim, comm).maxXSpread < 1e-6);
}

TEST_CASE("Couette sandwich against the exact periodic solution", "[.validation][couette]") {
    const Comm comm;
    const double end = std::getenv("CUBEFSI_COUETTE_END") ? std::atof(std::getenv("CUBEFSI_COUETTE_END")) : 16.0;
    double errors[2] = {0.0, 0.0};
    int level = 0;
    for (const int n : {8, 16}) {
        CaseConfig c = couetteCase(n, 8); // h = 1/32, 1/64
        c.time.end = end + 0.8;
        Simulation sim(c, comm);
        runTo(sim, end - 2.0);
        const auto before = test::gatherCells(sim, sim.state().velocity, 0, comm);
        runTo(sim, end);
        const auto after = test::gatherCells(sim, sim.state().velocity, 0, comm);
        double repeat = 0.0;
        for (std::size_t m = 0; m < before.size(); ++m) {
            repeat = std::max(repeat, std::abs(after[m] - before[m]));
        }
        const Profile phase0 = compare(sim, comm);
        runTo(sim, end + 0.8);
        const Profile phase08 = compare(sim, comm);
        const SolidDiagnostics d = sim.solid()->diagnostics();
        errors[level++] = std::max(phase0.maxError, phase08.maxError);
        if (comm.isRoot()) {
            std::cout << "couette h=1/" << 4 * n << ": max error phase 0 " << phase0.maxError << ", phase 0.8 "
                      << phase08.maxError << ", period repeat " << repeat << ", x-spread " << phase08.maxXSpread
                      << ", det F [" << d.detFMin << ", " << d.detFMax << "]\n";
            if (const char* dir = std::getenv("CUBEFSI_REPORT_DIR")) {
                std::ofstream summary(std::string(dir) + "/summary.csv", std::ios::app);
                summary << "couette,h=1/" << 4 * n << " t=" << end << ",max |u - exact| (phases 0, 0.8),"
                        << errors[level - 1] << "\n";
            }
        }
        CHECK(d.detFMin >= 0.95);
        CHECK(d.detFMax <= 1.05);
        CHECK(repeat <= 1e-3);              // the periodic state is reached
        CHECK(phase08.maxXSpread <= 1e-3); // no x-dependent mode (it grew to 0.06 without damping)
    }
    const double order = std::log2(errors[0] / errors[1]);
    if (comm.isRoot()) {
        std::cout << "couette observed order " << order << "\n";
    }
    CHECK(errors[0] <= 0.03);
    CHECK(errors[1] <= 0.015);
    CHECK(order >= 0.9);
}

// Study (not a pass/fail test): the growth of x-dependent modes from
// round-off. Prints, every 0.25, the largest amplitude over the rows of each
// x-Fourier mode k = 1 .. n/2 of u and v, and per row at the end the x-spread
// of u and v and the error of the row mean against the exact solution. This is how the instability of the purely elastic slab was
// measured (docs/method.md, "Artificial viscosity"). Environment:
// CUBEFSI_COUETTE_CELLS (8: h = 1/32; 16: 1/64), CUBEFSI_COUETTE_END (4),
// CUBEFSI_COUETTE_ALPHA (solid_model.artificial_viscosity),
// CUBEFSI_COUETTE_CELL_VELOCITY=1 (the paper's cell-velocity particles).
TEST_CASE("Couette sandwich: growth of x-modes (study)", "[.study][couette-modes]") {
    const Comm comm;
    const char* cells = std::getenv("CUBEFSI_COUETTE_CELLS");
    const char* endText = std::getenv("CUBEFSI_COUETTE_END");
    const char* alpha = std::getenv("CUBEFSI_COUETTE_ALPHA");
    const int n = cells != nullptr ? std::atoi(cells) : 8;
    const double end = endText != nullptr ? std::atof(endText) : 4.0;
    CaseConfig c = couetteCase(n, 8);
    c.time.end = end;
    if (alpha != nullptr) {
        c.artificialViscosity = std::atof(alpha);
    }
    if (std::getenv("CUBEFSI_COUETTE_CELL_VELOCITY") != nullptr) {
        c.particleVelocity = ParticleVelocity::Cell;
    }
    if (std::getenv("CUBEFSI_COUETTE_TENT_VOLUME") != nullptr) {
        c.volumeFractionKernel = VolumeFractionKernel::Tent;
    }
    Simulation sim(c, comm);
    const int rows = sim.state().grid().globalCells()[1];
    auto at = [n](int i, int gj) { return static_cast<std::size_t>((gj / n) * n * n + i + n * (gj % n)); };
    for (double t = 0.25; t <= end + 1e-9; t += 0.25) {
        runTo(sim, t);
        const auto u = test::gatherCells(sim, sim.state().velocity, 0, comm);
        const auto v = test::gatherCells(sim, sim.state().velocity, 1, comm);
        std::vector<double> ampU(static_cast<std::size_t>(n / 2 + 1), 0.0), ampV(ampU.size(), 0.0);
        for (int gj = 0; gj < rows; ++gj) {
            for (int k = 1; k <= n / 2; ++k) {
                std::complex<double> cu, cv;
                for (int i = 0; i < n; ++i) {
                    const std::complex<double> e = std::polar(1.0 / n, 2.0 * M_PI * k * i / n);
                    cu += u[at(i, gj)] * e;
                    cv += v[at(i, gj)] * e;
                }
                ampU[static_cast<std::size_t>(k)] = std::max(ampU[static_cast<std::size_t>(k)], std::abs(cu));
                ampV[static_cast<std::size_t>(k)] = std::max(ampV[static_cast<std::size_t>(k)], std::abs(cv));
            }
        }
        const SolidDiagnostics d = sim.solid()->diagnostics();
        if (comm.isRoot()) {
            std::cout << "t " << t << " error " << compare(sim, comm).maxError << " det F [" << d.detFMin << ", "
                      << d.detFMax << "] |u_k|";
            for (int k = 1; k <= n / 2; ++k) {
                std::cout << " " << ampU[static_cast<std::size_t>(k)];
            }
            std::cout << " |v_k|";
            for (int k = 1; k <= n / 2; ++k) {
                std::cout << " " << ampV[static_cast<std::size_t>(k)];
            }
            std::cout << std::endl;
        }
        if (t > end - 0.1 && comm.isRoot()) {
            for (int gj = 0; gj < rows; ++gj) {
                double lo = 1e300, hi = -1e300, loV = 1e300, hiV = -1e300;
                for (int i = 0; i < n; ++i) {
                    lo = std::min(lo, u[at(i, gj)]);
                    hi = std::max(hi, u[at(i, gj)]);
                    loV = std::min(loV, v[at(i, gj)]);
                    hiV = std::max(hiV, v[at(i, gj)]);
                }
                double mean = 0.0;
                for (int i = 0; i < n; ++i) {
                    mean += u[at(i, gj)] / n;
                }
                const double y = -1.0 + (gj + 0.5) * sim.state().grid().dx();
                std::cout << "y " << y << " x-spread u " << hi - lo << " v " << hiV - loV << " |mean u - exact| "
                          << std::abs(mean - exactCouette(y, sim.state().time)) << "\n";
            }
        }
    }
}
