// FSI benchmarks S2-S5 of docs/verification.md: short smoke tests of their
// case files (cases/soft_disc_cavity.yaml, soft_sphere_cube.yaml,
// disc_taylor_green.yaml, heavy_disc_settling.yaml) at coarse resolutions,
// run by the suite at 1-4 ranks. The long validation runs of the same files
// are scripts/validate.py's. Time steps: the case's CFL controller, the last
// steps before a sample time shortened so that samples land exactly.
//
// Energy of S4 (2D, every step):
//   kinetic     sum_cells 1/2 rho |u|^2 h^2   (cell-centred u, mixture rho)
//   strain      sum_p V_p G/2 (tr B - 2), B = F F^T of the particle's 2x2 F
//   dissipation rate  sum_cells 2 mu D:D h^2, mu the mixture viscosity and
//               D_ab = (d_b u_a + d_a u_b) / 2 with d_b u_a the central
//               difference (u_a(i + e_b) - u_a(i - e_b)) / (2h) of the cell
//               velocity; at the walls the ghost cells of the slip boundary
//               fill (mirror: tangential even, normal odd) close the stencil.
//   dissipated  the trapezoid-rule time integral of the rate over the steps.
//   scheme power  (cross-check) -sum_cells u_c . (div tau)_c h^2 with the
//               predictor's own face stresses: what the discrete viscous term
//               removes, grid-scale motion included (which central
//               differences do not see).
//   kinetic_faces  sum_faces 1/2 rho_f U_f^2 h^2 (rho_f the mean of the two
//               cells): the kinetic energy of the projected face velocities,
//               recorded as a cross-check of the cell-centred one.
// The smoke test bounds the drift of the sum (cell-centred kinetic energy)
// with either dissipation.
#include "core/TimeStepControl.hpp"
#include "core/solid/DeformationGradient.hpp"
#include "cube/CellLoops.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/ParticleTestUtil.hpp"
#include "tests/support/SerialReference.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

// ---------------------------------------------------------------- utilities

// Advances to time t exactly with the controller's steps. Instead of leaving a
// sliver the last two steps share what remains (AB2's variable-step weights
// blow up after a tiny step). afterStep(dt) runs after every step.
void advanceTo(Simulation& sim, double t, const Comm& comm,
               const std::function<void(double)>& afterStep = {}) {
    SimulationState& s = sim.state();
    const double wave = sim.solid() != nullptr ? sim.solid()->maxWaveSpeed() : 0.0;
    while (s.time < t - 1e-12 * std::max(1.0, std::abs(t))) {
        const double remaining = t - s.time;
        double dt = nextTimeStep(s, sim.config(), comm, wave);
        if (remaining <= dt * (1.0 + 1e-12)) {
            dt = remaining;
        } else if (remaining < 2.0 * dt) {
            dt = 0.5 * remaining;
        }
        const StepReport r = sim.step(dt);
        if (afterStep) {
            afterStep(r.dt);
        }
    }
}

struct ParticleExtent {
    Vec3 lo = Vec3::Constant(1e300);
    Vec3 hi = Vec3::Constant(-1e300);
    long long outside = 0;    // particles outside the closed domain box
    long long atLowWallY = 0; // particles within 1e-6 h of y = lo_y (held there by advect's clamp)
};

ParticleExtent particleExtent(const Simulation& sim, const Comm& comm) {
    const CubeGrid& g = sim.state().grid();
    const int d = g.dimension();
    const Vec3 lo = g.lo(), hi = g.hi();
    ParticleExtent e;
    long long outside = 0, atWall = 0;
    test::forEachParticle(sim.state().particles, [&](const ParticleSet& set, std::size_t p) {
        bool out = false;
        for (int a = 0; a < d; ++a) {
            const double x = set.x(a)[p];
            e.lo[a] = std::min(e.lo[a], x);
            e.hi[a] = std::max(e.hi[a], x);
            out = out || x < lo[a] || x > hi[a];
        }
        outside += out ? 1 : 0;
        atWall += set.x(1)[p] - lo[1] < 1e-6 * g.dx() ? 1 : 0;
    });
    for (int a = 0; a < d; ++a) {
        e.lo[a] = comm.min(e.lo[a]);
        e.hi[a] = comm.max(e.hi[a]);
    }
    e.outside = comm.sum(outside);
    e.atLowWallY = comm.sum(atWall);
    return e;
}

// ---------------------------------------------------------------- cases

// S2: cases/soft_disc_cavity.yaml (Zhao, Freund & Moser 2008) on 32^2 cells.
CaseConfig s2Case(double end) {
    return test::loadCaseFile("soft_disc_cavity.yaml",
                              {"mesh.cells_per_cube=8", test::setting("time.end", end)});
}

// S3: cases/soft_sphere_cube.yaml (lid z = 1 moving in +x) on 16^3 cells.
CaseConfig s3Case() {
    return test::loadCaseFile("soft_sphere_cube.yaml", {"mesh.cubes=[2,2,2]"});
}

// S4: cases/disc_taylor_green.yaml (Jain, Kamrin & Mani 2019) on 32^2 cells,
// in the benchmark's own box [0, 1]^2 with the disc at its centre, and the
// fluid at rest: runS4 sets the benchmark's velocity, which the case file can
// only express in a translated box.
constexpr double kS4U0 = 0.05;
constexpr double kS4K = 2.0 * M_PI;

CaseConfig s4Case(double end) {
    return test::loadCaseFile("disc_taylor_green.yaml",
                              {"mesh.cells_per_cube=8", test::setting("time.end", end),
                               "domain.lo=[0,0]", "domain.hi=[1,1]",
                               "solids.0.shape.center=[0.5,0.5]", "initial.velocity=rest"});
}

Vec3 s4Velocity(const Vec3& x) {
    return Vec3(kS4U0 * kS4K * std::sin(kS4K * x[0]) * std::cos(kS4K * x[1]),
                -kS4U0 * kS4K * std::cos(kS4K * x[0]) * std::sin(kS4K * x[1]), 0.0);
}

// S5: cases/heavy_disc_settling.yaml on 32 x 64 cells.
CaseConfig s5Case(double end) {
    return test::loadCaseFile("heavy_disc_settling.yaml",
                              {"mesh.cells_per_cube=16", test::setting("time.end", end)});
}

// ---------------------------------------------------------------- S4 energy

struct Energy {
    double kinetic = 0.0, strain = 0.0, dissipationRate = 0.0;
    // The strain energy of the cells' F (sum over cells with F of
    // min(phi, 1) V G/2 (tr B - d)) and the counts of cells whose F is
    // computed (valid) or extended: where the particles' strain jumps.
    double strainCells = 0.0, validCells = 0.0, extendedCells = 0.0;
    double schemePower = 0.0;  // what the discrete viscous term removes (a cross-check)
    double kineticFaces = 0.0; // the same from the face velocities U_f (a cross-check)
};

Energy energy(const Simulation& sim, const Comm& comm) {
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    const int d = s.dimension();
    const double h = s.grid().dx();
    const double cell = std::pow(h, d);
    double kinetic = 0.0, rate = 0.0, kineticFaces = 0.0, power = 0.0;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView rho = s.density.view(cube.local);
        const ConstFieldView mu = s.viscosity.view(cube.local);
        ConstFieldView u[3], uf[3];
        for (int a = 0; a < d; ++a) {
            u[a] = s.velocity.view(cube.local, a);
            uf[a] = s.faceVelocity.view(cube.local, a);
        }
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    double u2 = 0.0;
                    double grad[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}; // grad[a][b] = d_b u_a
                    for (int a = 0; a < d; ++a) {
                        u2 += u[a](i, j, k) * u[a](i, j, k);
                        for (int b = 0; b < d; ++b) {
                            const int di = b == 0, dj = b == 1, dk = b == 2;
                            grad[a][b] =
                                (u[a](i + di, j + dj, k + dk) - u[a](i - di, j - dj, k - dk)) /
                                (2.0 * h);
                        }
                    }
                    double dd = 0.0;
                    for (int a = 0; a < d; ++a) {
                        for (int b = 0; b < d; ++b) {
                            const double D = 0.5 * (grad[a][b] + grad[b][a]);
                            dd += D * D;
                        }
                    }
                    // The viscous power of the scheme, -u_c . (div tau)_c V with
                    // the predictor's face stresses (compact normal derivative,
                    // averaged tangential ones, mean face viscosity).
                    double divTau[3] = {0.0, 0.0, 0.0};
                    for (int a = 0; a < d; ++a) {
                        const int ea[3] = {a == 0, a == 1, a == 2};
                        for (int side = 0; side < 2; ++side) {
                            const int ri = i + side * ea[0], rj = j + side * ea[1],
                                      rk = k + side * ea[2];
                            const int li = ri - ea[0], lj = rj - ea[1], lk = rk - ea[2];
                            const double muF = 0.5 * (mu(li, lj, lk) + mu(ri, rj, rk));
                            for (int m = 0; m < d; ++m) {
                                double tau = (u[m](ri, rj, rk) - u[m](li, lj, lk)) / h;
                                if (m == a) {
                                    tau *= 2.0;
                                } else {
                                    const int t[3] = {m == 0, m == 1, m == 2};
                                    tau += 0.25 / h *
                                           (u[a](ri + t[0], rj + t[1], rk + t[2]) -
                                            u[a](ri - t[0], rj - t[1], rk - t[2]) +
                                            u[a](li + t[0], lj + t[1], lk + t[2]) -
                                            u[a](li - t[0], lj - t[1], lk - t[2]));
                                }
                                divTau[m] += (side == 0 ? -1.0 : 1.0) * muF * tau / h;
                            }
                        }
                    }
                    for (int m = 0; m < d; ++m) {
                        power -= u[m](i, j, k) * divTau[m] * cell;
                    }
                    kinetic += 0.5 * rho(i, j, k) * u2 * cell;
                    rate += 2.0 * mu(i, j, k) * dd * cell;
                    // Low faces of every cell: every face of the domain once
                    // except the high walls, where U_f = 0.
                    for (int a = 0; a < d; ++a) {
                        const int di = a == 0, dj = a == 1, dk = a == 2;
                        const double rhoF = 0.5 * (rho(i, j, k) + rho(i - di, j - dj, k - dk));
                        kineticFaces += 0.5 * rhoF * uf[a](i, j, k) * uf[a](i, j, k) * cell;
                    }
                }
            }
        }
    });
    double strainCells = 0.0, validCells = 0.0, extendedCells = 0.0;
    const DeformationGradient* cellDeformation = sim.solid()->cellDeformation();
    REQUIRE(cellDeformation != nullptr); // the reference map's F at the cells
    const Field& cellF = cellDeformation->values();
    const Field& cellMask = cellDeformation->mask();
    const double G = sim.config().solids.front().material.shearModulus;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView mask = cellMask.view(cube.local);
        const ConstFieldView phi = s.volumeFraction.view(cube.local);
        ConstFieldView F[9];
        for (int c = 0; c < d * d; ++c) {
            F[c] = cellF.view(cube.local, c);
        }
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    if (mask(i, j, k) <= 0.5) {
                        continue;
                    }
                    (mask(i, j, k) > 1.5 ? extendedCells : validCells) += 1.0;
                    double trB = 0.0;
                    for (int c = 0; c < d * d; ++c) {
                        trB += F[c](i, j, k) * F[c](i, j, k);
                    }
                    strainCells += std::min(1.0, phi(i, j, k)) * cell * 0.5 * G * (trB - d);
                }
            }
        }
    });
    double strain = 0.0;
    test::forEachParticle(s.particles, [&](const ParticleSet& set, std::size_t p) {
        const double G =
            sim.config().solids[static_cast<std::size_t>(set.bodies()[p])].material.shearModulus;
        double trB = 0.0; // tr(F F^T) = sum of F_rc^2 over the d x d block
        for (int r = 0; r < d; ++r) {
            for (int c = 0; c < d; ++c) {
                const double F = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                trB += F * F;
            }
        }
        strain += set.volume()[p] * 0.5 * G * (trB - d);
    });
    return Energy{comm.sum(kinetic),     comm.sum(strain),      comm.sum(rate),
                  comm.sum(strainCells), comm.sum(validCells),  comm.sum(extendedCells),
                  comm.sum(power),       comm.sum(kineticFaces)};
}

struct EnergyBudget {
    // t, kinetic, strain, dissipated, total, kinetic from U_f, dissipated and total with the
    // scheme's power
    std::vector<std::array<double, 8>> rows;
    double maxRelativeDrift = 0.0; // max |total - total(0)| / total(0)
    double timeOfMaxDrift = 0.0;
    double maxRelativeDriftFaces = 0.0;  // the same with the kinetic energy of U_f
    double maxRelativeDriftScheme = 0.0; // the same with the scheme's viscous power
    double finalRelativeDrift = 0.0;
    double maxStepError = 0.0; // max over steps of |change of the total in one step| / total(0)
    double timeOfMaxStepError = 0.0;
    // Every step: t, kinetic, strain (particles), strain (cells), valid cells, extended cells.
    std::vector<std::array<double, 6>> stepRows;
    long long steps = 0;
};

// Runs S4 to `end`, evaluating the energies after every step into `budget`
// (filled as it goes, so a run that fails keeps what it had).
void runS4(Simulation& sim, const Comm& comm, double end, double sampleEvery,
           EnergyBudget& budget) {
    sim.setVelocity(s4Velocity);
    Energy e = energy(sim, comm);
    double dissipated = 0.0, dissipatedScheme = 0.0;
    double prevRate = e.dissipationRate, prevPower = e.schemePower;
    const double total0 = e.kinetic + e.strain;
    auto push = [&]() {
        const double total = e.kinetic + e.strain + dissipated;
        budget.rows.push_back({sim.state().time, e.kinetic, e.strain, dissipated, total,
                               e.kineticFaces, dissipatedScheme,
                               e.kinetic + e.strain + dissipatedScheme});
        budget.finalRelativeDrift = (total - total0) / total0;
    };
    push();
    long long sample = 0;
    while (sim.state().time < end - 1e-12) {
        ++sample;
        advanceTo(sim, std::min(end, sample * sampleEvery), comm, [&](double dt) {
            const double totalBefore = e.kinetic + e.strain + dissipated;
            e = energy(sim, comm);
            dissipated += 0.5 * dt * (prevRate + e.dissipationRate);
            prevRate = e.dissipationRate;
            dissipatedScheme += 0.5 * dt * (prevPower + e.schemePower);
            prevPower = e.schemePower;
            budget.maxRelativeDriftScheme =
                std::max(budget.maxRelativeDriftScheme,
                         std::abs(e.kinetic + e.strain + dissipatedScheme - total0) / total0);
            const double total = e.kinetic + e.strain + dissipated;
            if (std::abs(total - totalBefore) / total0 > budget.maxStepError) {
                budget.maxStepError = std::abs(total - totalBefore) / total0;
                budget.timeOfMaxStepError = sim.state().time;
            }
            budget.stepRows.push_back({sim.state().time, e.kinetic, e.strain, e.strainCells,
                                       e.validCells, e.extendedCells});
            if (std::abs(total - total0) / total0 > budget.maxRelativeDrift) {
                budget.maxRelativeDrift = std::abs(total - total0) / total0;
                budget.timeOfMaxDrift = sim.state().time;
            }
            const double totalFaces = e.kineticFaces + e.strain + dissipated;
            budget.maxRelativeDriftFaces =
                std::max(budget.maxRelativeDriftFaces, std::abs(totalFaces - total0) / total0);
            ++budget.steps;
        });
        push();
    }
}

} // namespace

// ======================================================================
// Smoke tests (CI, 1-4 ranks)
// ======================================================================

TEST_CASE("S2 smoke: soft disc in the lid cavity, 32^2 to t = 0.5", "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s2Case(0.5), comm);
    const double area0 = sim.solid()->diagnostics().clippedMeshVolume;
    advanceTo(sim, 0.5, comm);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 c = d.bodies[0].centroid;
    const double areaChange = (d.clippedMeshVolume - area0) / area0;
    if (comm.isRoot()) {
        std::cout << std::setprecision(8) << "s2 smoke: centroid (" << c[0] << ", " << c[1]
                  << "), det F [" << d.detFMin << ", " << d.detFMax << "], area change "
                  << areaChange << "\n";
    }
    // Measured: centroid (0.5774, 0.4951) from (0.6, 0.5), det F in
    // [0.9924, 1.0041], area change -2.6e-5. The bounds: half the
    // displacement, twice the deviations.
    CHECK(std::isfinite(c[0]));
    CHECK(d.detFMin >= 0.985);
    CHECK(d.detFMax <= 1.008);
    CHECK(c[0] < 0.589);  // the primary vortex carries the disc clockwise: left ...
    CHECK(c[1] < 0.4975); // ... and down
    CHECK(std::abs(areaChange) < 5e-5);
}

TEST_CASE("S3 smoke: soft sphere in the lid cube, 16^3, 10 steps", "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s3Case(), comm);
    const double volume0 = sim.solid()->diagnostics().clippedMeshVolume;
    for (int n = 0; n < 10; ++n) {
        sim.step();
    }
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 x = d.bodies[0].centroid;
    const double volumeChange = (d.clippedMeshVolume - volume0) / volume0;
    if (comm.isRoot()) {
        std::cout << std::setprecision(8) << "s3 smoke: t " << sim.state().time << ", centroid ("
                  << x[0] << ", " << x[1] << ", " << x[2] << "), mean velocity ("
                  << d.bodies[0].meanVelocity.transpose() << "), det F [" << d.detFMin << ", "
                  << d.detFMax << "], volume change " << volumeChange << "\n";
    }
    // Ten full CFL steps of the lid: dt = cfl h / U_lid = 0.5 / 16 (the
    // sphere's wave speed, sqrt(G / rho) = 0.32, is below the lid's 1).
    CHECK(sim.state().time == Approx(10 * 0.5 / 16).epsilon(1e-12));
    // Measured: centroid x 0.5899 from 0.6, det F in [0.9966, 1.0017],
    // volume change -4.5e-6. The bounds: half the displacement, twice the
    // deviations.
    CHECK(std::isfinite(x.norm()));
    CHECK(d.detFMin >= 0.993);
    CHECK(d.detFMax <= 1.0035);
    CHECK(std::abs(volumeChange) < 1e-5);
    CHECK(x[0] <
          0.595); // the lid flow starts near the top, the return flow below pushes the sphere to -x
}

TEST_CASE("S4 smoke: disc in a Taylor-Green vortex, 32^2 to t = 0.1, energy budget within 0.3 %",
          "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s4Case(0.1), comm);
    EnergyBudget b;
    runS4(sim, comm, 0.1, 0.02, b);
    const auto& last = b.rows.back();
    if (comm.isRoot()) {
        std::cout << std::setprecision(8) << "s4 smoke: kinetic " << b.rows.front()[1] << " -> "
                  << last[1] << ", strain " << last[2] << ", dissipated " << last[3]
                  << ", max drift " << b.maxRelativeDrift << ", with the scheme's power "
                  << b.maxRelativeDriftScheme << "\n";
    }
    // Measured: kinetic energy 0.02467 -> 0.02052, strain energy 0.00366 at
    // t = 0.1, largest drift of the energy sum 0.14 % (with the scheme's
    // viscous power 0.19 %).
    CHECK(b.rows.front()[1] > 0.0);
    CHECK(last[2] > 0.0018); // the vortex strains the disc
    CHECK(b.maxRelativeDrift <= 0.003);
    CHECK(b.maxRelativeDriftScheme <= 0.004);
}

TEST_CASE("S5 smoke: heavy disc settling, 32 x 64 to t = 0.5", "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s5Case(0.5), comm);
    advanceTo(sim, 0.5, comm);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 c = d.bodies[0].centroid;
    const ParticleExtent e = particleExtent(sim, comm);
    if (comm.isRoot()) {
        std::cout << std::setprecision(8) << "s5 smoke: centroid (" << c[0] << " (" << c[0] - 0.5
                  << " off the axis)"
                  << ", " << c[1] << "), velocity y " << d.bodies[0].meanVelocity[1] << ", det F ["
                  << d.detFMin << ", " << d.detFMax << "], particles outside " << e.outside << "\n";
    }
    // Measured: the centroid drops by 0.0197 to y = 1.4803 and stays on the
    // axis to 1.1e-16, mean velocity y -0.068, det F in [0.9977, 1.0056].
    // The bounds: half the drop and the speed, twice the deviations.
    CHECK(std::isfinite(c[1]));
    CHECK(c[1] < 1.5 - 0.0098);
    CHECK(d.bodies[0].meanVelocity[1] < -0.034);
    CHECK(std::abs(c[0] - 0.5) < 1e-13); // symmetric
    CHECK(e.outside == 0);
    CHECK(d.detFMin >= 0.995);
    CHECK(d.detFMax <= 1.011);
}

TEST_CASE("S3 smoke: 20 steps of the sphere in the lid cube do not depend on the rank count",
          "[solid][mpi][benchmarks]") {
    const CaseConfig c = s3Case();
    struct Result {
        std::vector<std::vector<double>> u;
        SolidBodyDiagnostics body;
    };
    const auto [parallel, serial] = test::parallelAndSerial(Comm(), [&](const Comm& comm) {
        Simulation sim(c, comm);
        for (int n = 0; n < 20; ++n) {
            sim.step();
        }
        Result r;
        for (int a = 0; a < 3; ++a) {
            r.u.push_back(test::gatherCells(sim, sim.state().velocity, a, comm));
        }
        r.body = sim.solid()->diagnostics().bodies[0];
        return r;
    });
    double du = 0.0;
    for (int a = 0; a < 3; ++a) {
        du = std::max(du, test::maxAbsDifference(serial.u[static_cast<std::size_t>(a)],
                                                 parallel.u[static_cast<std::size_t>(a)]));
    }
    const double dc = (serial.body.centroid - parallel.body.centroid).norm();
    const double dv = (serial.body.meanVelocity - parallel.body.meanVelocity).norm();
    INFO("max |du| " << du << ", centroid " << dc << ", mean velocity " << dv);
    // Bit for bit (measured 0 at 2-4 ranks).
    CHECK(du == 0.0);
    CHECK(dc == 0.0);
    CHECK(dv == 0.0);
}
