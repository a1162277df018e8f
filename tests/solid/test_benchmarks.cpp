// FSI benchmarks S2-S5 of docs/verification.md.
//
// Each benchmark has a short smoke test that the suite runs at 1-4 ranks
// ("[solid]") and a long validation run (hidden tag "[.validation]" plus
// "[s2]" .. "[s5]") that scripts/validate.sh starts. Validation runs print
// their figures and, when CUBEFSI_REPORT_DIR is set, append them to
// $CUBEFSI_REPORT_DIR/summary.csv (rows case,run,quantity,value) and write the
// CSV files scripts/validation_report.py plots:
//   s2_centroid_<n>.csv         t, x, y (+ area change, det F percentiles, max |sigma|)
//   s2_shape_<n>_t<T>.csv       disc outline (outermost particle per reference angle)
//   s3_centroid_<n>.csv         t, x, y, z (+ volume change, det F percentiles)
//   s4_energy_<n>.csv           t, kinetic, strain, dissipated, total (+ kinetic from U_f)
//   s4_steps_<n>.csv            every step: kinetic, strain of the particles and of the cells' F, valid and extended cells
//   s5_centroid_<n>.csv         t, x, y, vx, vy, volume change, lowest particle y, det F range
// A run that fails numerically (NaN, CFL > 1) records the time and step of
// the failure ("NUMERICAL FAILURE at t") with what it measured until then, and
// fails its test case. Time steps: the case's CFL controller (cfl 0.5), the
// last steps before a sample time shortened so that samples land exactly.
//
// Environment (all optional):
//   CUBEFSI_S2_END, CUBEFSI_S2_END_<n>, CUBEFSI_S2_SIZES (default 64,128,256)
//   CUBEFSI_S3_END, CUBEFSI_S3_END_<n>, CUBEFSI_S3_SIZES (default 32,64)
//   CUBEFSI_S4_END (default 1), CUBEFSI_S5_END (default 24: the run stops once the disc is at rest)
//   CUBEFSI_S4_CELLS, CUBEFSI_S4_CFL, CUBEFSI_S4_ALPHA (solid_model.artificial_viscosity),
//   CUBEFSI_S4_PPC (particles per cell and direction), CUBEFSI_S4_G (shear modulus),
//   CUBEFSI_VF_KERNEL=tent (solid_model.volume_fraction_kernel), CUBEFSI_STRESS_TRANSFER=cells
//   or faces (solid_model.stress_transfer),
//   CUBEFSI_S2_ALPHA, CUBEFSI_S3_ALPHA, CUBEFSI_S5_CFL, CUBEFSI_S5_ALPHA: studies only (the benchmarks use
//   cfl 0.5 and alpha 0.1, except S3: 0.2 and S5: 0.5, as their case files)
// Resolutions may run in separate processes: the path comparisons read the
// other resolution's centroid CSV from the report directory.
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
// The target (total within 2 %) is checked with the cell-centred kinetic
// energy, as specified.
#include "core/TimeStepControl.hpp"
#include "core/base/Error.hpp"
#include "tests/support/FluidCases.hpp"
#include "tests/support/SolidCases.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

// ---------------------------------------------------------------- utilities

double envDouble(const std::string& name, double fallback) {
    const char* v = std::getenv(name.c_str());
    return v != nullptr && *v != '\0' ? std::atof(v) : fallback;
}

std::vector<int> envSizes(const char* name, std::vector<int> fallback) {
    const char* v = std::getenv(name);
    if (v == nullptr || *v == '\0') {
        return fallback;
    }
    std::vector<int> out;
    std::stringstream in(v);
    std::string item;
    while (std::getline(in, item, ',')) {
        if (!item.empty()) {
            out.push_back(std::atoi(item.c_str()));
        }
    }
    return out;
}

std::string reportDir() {
    const char* dir = std::getenv("CUBEFSI_REPORT_DIR");
    return dir != nullptr ? std::string(dir) : std::string();
}

// Prints one figure on rank 0 and appends it to summary.csv when a report
// directory is set. Names must not contain commas.
void record(const Comm& comm, const std::string& bench, const std::string& run, const std::string& quantity,
            double value) {
    if (!comm.isRoot()) {
        return;
    }
    std::cout << bench << " | " << run << " | " << quantity << " = " << std::setprecision(8) << value << std::endl;
    if (const std::string dir = reportDir(); !dir.empty()) {
        std::ofstream summary(dir + "/summary.csv", std::ios::app);
        summary << bench << "," << run << "," << quantity << "," << std::setprecision(10) << value << "\n";
    }
}

std::string formatTime(double t) {
    std::ostringstream s;
    s << t;
    return s.str();
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Advances to time t exactly with the controller's steps. Instead of leaving a
// sliver the last two steps share what remains (AB2's variable-step weights
// blow up after a tiny step). afterStep(dt) runs after every step.
void advanceTo(Simulation& sim, double t, const Comm& comm, const std::function<void(double)>& afterStep = {}) {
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

// Runs body(); a NumericalError (NaN, CFL > 1: thrown on every rank) is
// recorded as the time and step of failure and reported; returns false then.
bool guarded(const Comm& comm, const Simulation& sim, const std::string& bench, const std::string& run,
             const std::function<void()>& body) {
    try {
        body();
        return true;
    } catch (const NumericalError& e) {
        record(comm, bench, run, "NUMERICAL FAILURE at t", sim.state().time);
        record(comm, bench, run, "NUMERICAL FAILURE at step", static_cast<double>(sim.state().step));
        if (comm.isRoot()) {
            std::cout << bench << " | " << run << " | failure: " << e.what() << std::endl;
        }
        return false;
    }
}

// Position x and reference map X of every particle of `body`, on rank 0
// (empty elsewhere): {x0, x1, x2, X0, X1, X2} per particle.
std::vector<std::array<double, 6>> gatherParticles(const Simulation& sim, const Comm& comm, int body) {
    std::vector<double> local;
    const ParticleContainer& particles = sim.state().particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (set.bodies()[p] != body) {
                continue;
            }
            for (int a = 0; a < 3; ++a) {
                local.push_back(set.x(a)[p] - set.wrapShift(a)[p]);
            }
            for (int a = 0; a < 3; ++a) {
                local.push_back(set.refMap(a)[p]);
            }
        }
    }
    int mine = static_cast<int>(local.size());
    std::vector<int> counts(static_cast<std::size_t>(comm.size()));
    MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm.raw());
    std::vector<int> displs(counts.size(), 0);
    int total = 0;
    if (comm.isRoot()) {
        for (std::size_t r = 0; r < counts.size(); ++r) {
            displs[r] = total;
            total += counts[r];
        }
    }
    std::vector<double> all(static_cast<std::size_t>(total));
    MPI_Gatherv(local.data(), mine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE, 0,
                comm.raw());
    std::vector<std::array<double, 6>> out(all.size() / 6);
    for (std::size_t p = 0; p < out.size(); ++p) {
        for (int c = 0; c < 6; ++c) {
            out[p][static_cast<std::size_t>(c)] = all[6 * p + static_cast<std::size_t>(c)];
        }
    }
    return out;
}

// The outline of a 2D body: for each of `bins` reference angles around
// `centre`, the particle farthest from it in the reference configuration.
// Rows: x, y, reference angle, in angle order.
std::vector<std::array<double, 3>> outline(const std::vector<std::array<double, 6>>& particles, double cx, double cy,
                                           int bins) {
    std::vector<double> best(static_cast<std::size_t>(bins), -1.0);
    std::vector<std::array<double, 3>> rows(static_cast<std::size_t>(bins));
    for (const auto& p : particles) {
        const double dx = p[3] - cx, dy = p[4] - cy;
        const double theta = std::atan2(dy, dx);
        const int b = std::clamp(static_cast<int>((theta + M_PI) / (2.0 * M_PI) * bins), 0, bins - 1);
        const double r = std::hypot(dx, dy);
        if (r > best[static_cast<std::size_t>(b)]) {
            best[static_cast<std::size_t>(b)] = r;
            rows[static_cast<std::size_t>(b)] = {p[0], p[1], theta};
        }
    }
    std::vector<std::array<double, 3>> out;
    for (int b = 0; b < bins; ++b) {
        if (best[static_cast<std::size_t>(b)] >= 0.0) {
            out.push_back(rows[static_cast<std::size_t>(b)]);
        }
    }
    return out;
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
    const ParticleContainer& particles = sim.state().particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            bool out = false;
            for (int a = 0; a < d; ++a) {
                const double x = set.x(a)[p];
                e.lo[a] = std::min(e.lo[a], x);
                e.hi[a] = std::max(e.hi[a], x);
                out = out || x < lo[a] || x > hi[a];
            }
            outside += out ? 1 : 0;
            atWall += set.x(1)[p] - lo[1] < 1e-6 * g.dx() ? 1 : 0;
        }
    }
    for (int a = 0; a < d; ++a) {
        e.lo[a] = comm.min(e.lo[a]);
        e.hi[a] = comm.max(e.hi[a]);
    }
    e.outside = comm.sum(outside);
    e.atLowWallY = comm.sum(atWall);
    return e;
}

using Trajectory = std::vector<std::array<double, 4>>; // t, x, y, z

// Max distance between two centroid paths sampled at the same times (rows
// matched by time; -1 when they share no time).
double pathDistance(const Trajectory& a, const Trajectory& b, int dim, double* until) {
    double worst = -1.0;
    std::size_t j = 0;
    *until = 0.0;
    for (const auto& ra : a) {
        while (j < b.size() && b[j][0] < ra[0] - 1e-9) {
            ++j;
        }
        if (j < b.size() && std::abs(b[j][0] - ra[0]) <= 1e-9) {
            double d2 = 0.0;
            for (int c = 1; c <= dim; ++c) {
                d2 += (ra[static_cast<std::size_t>(c)] - b[j][static_cast<std::size_t>(c)]) *
                      (ra[static_cast<std::size_t>(c)] - b[j][static_cast<std::size_t>(c)]);
            }
            worst = std::max(worst, std::sqrt(d2));
            *until = ra[0];
        }
    }
    return worst;
}

// Reads t and the centroid columns of an s2/s3 centroid CSV written by an
// earlier run (empty when there is none).
Trajectory readTrajectory(const std::string& path, int dim) {
    Trajectory out;
    std::ifstream in(path);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 't') {
            continue;
        }
        std::stringstream s(line);
        std::string item;
        std::array<double, 4> row{0.0, 0.0, 0.0, 0.0};
        for (int c = 0; c <= dim && std::getline(s, item, ','); ++c) {
            row[static_cast<std::size_t>(c)] = std::atof(item.c_str());
        }
        out.push_back(row);
    }
    return out;
}

// Runs the path comparison between resolutions a < b (in memory, else from
// the CSV files of the report directory, so resolutions can run in separate
// processes) and records it when at least one of them ran in this process.
void comparePaths(const Comm& comm, const std::string& bench, const std::map<int, Trajectory>& runs, int a, int b,
                  int dim) {
    auto find = [&](int n) {
        if (auto it = runs.find(n); it != runs.end()) {
            return it->second;
        }
        const std::string dir = reportDir();
        return dir.empty() ? Trajectory{} : readTrajectory(dir + "/" + bench + "_centroid_" + std::to_string(n) + ".csv", dim);
    };
    if (runs.count(a) == 0 && runs.count(b) == 0) {
        return; // neither ran in this process: an earlier run has reported the pair
    }
    const Trajectory ta = find(a), tb = find(b);
    if (ta.empty() || tb.empty()) {
        return;
    }
    double until = 0.0;
    const double d = pathDistance(ta, tb, dim, &until);
    const std::string cells = dim == 2 ? "^2" : "^3";
    record(comm, bench, std::to_string(a) + cells + " vs " + std::to_string(b) + cells,
           "max centroid distance at equal times (t <= " + formatTime(until) + ")", d);
}

// ---------------------------------------------------------------- cases

// solid_model.artificial_viscosity of the S5 case file (the others: the default).
constexpr double kS5Alpha = 0.5;

// S2: soft disc in the Re 100 lid cavity (Zhao, Freund & Moser 2008).
CaseConfig s2Case(int cubes, int n, double end) {
    CaseConfig c = test::discInCavityCase(1.0, cubes, n);
    c.name = "soft_disc_cavity";
    c.time.end = end;
    c.artificialViscosity = envDouble("CUBEFSI_S2_ALPHA", c.artificialViscosity); // study only
    return test::withStudySwitches(c);
}

// S3: soft sphere in the lid cube (lid z = 1 moving in +x).
CaseConfig s3Case(int cubes, int n, double end) {
    CaseConfig c;
    c.name = "soft_sphere_cube";
    c.domain.dimension = 3;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, cubes};
    c.mesh.cellsPerCube = n;
    c.fluid.density = 1.0;
    c.fluid.viscosity = 0.01;
    c.boundary.faces[5].velocity = {1.0, 0.0, 0.0}; // lid z = 1
    SolidConfig sphere;
    sphere.name = "sphere";
    sphere.shape.kind = ShapeKind::Sphere;
    sphere.shape.center = {0.6, 0.5, 0.5};
    sphere.shape.radius = 0.2;
    sphere.material = {1.0, 0.1, 0.01};
    sphere.particlesPerCell = {2, 2, 2};
    c.solids.push_back(sphere);
    c.time.end = end;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    // With the face transfer alpha = 0.1 ends in a CFL failure at t = 4.98 at
    // 32^3 (the sphere pressed against the lid); 0.2 and 0.3 run (docs/verification.md, S3).
    c.artificialViscosity = envDouble("CUBEFSI_S3_ALPHA", c.artificialViscosity);
    return test::withStudySwitches(c);
}

// S4: soft disc in a Taylor-Green vortex (Jain, Kamrin & Mani 2019), free-slip box.
constexpr double kS4U0 = 0.05;
constexpr double kS4K = 2.0 * M_PI;
constexpr double kS4G = 1.0;

CaseConfig s4Case(int cubes, int n, double end) {
    CaseConfig c;
    c.name = "disc_taylor_green";
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, 1};
    c.mesh.cellsPerCube = n;
    c.fluid.density = 1.0;
    c.fluid.viscosity = 0.001;
    for (int f = 0; f < 4; ++f) {
        c.boundary.faces[static_cast<std::size_t>(f)].type = FaceType::Slip;
    }
    SolidConfig disc;
    disc.name = "disc";
    disc.shape.kind = ShapeKind::Circle;
    disc.shape.center = {0.5, 0.5, 0.0};
    disc.shape.radius = 0.2;
    disc.material = {1.0, envDouble("CUBEFSI_S4_G", kS4G), 0.0}; // study only: the benchmark's G is 1
    c.artificialViscosity = envDouble("CUBEFSI_S4_ALPHA", c.artificialViscosity);
    const int ppc = static_cast<int>(envDouble("CUBEFSI_S4_PPC", 2));
    disc.particlesPerCell = {ppc, ppc, 1};
    c.solids.push_back(disc);
    c.time.end = end;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    return test::withStudySwitches(c);
}

Vec3 s4Velocity(const Vec3& x) {
    return Vec3(kS4U0 * kS4K * std::sin(kS4K * x[0]) * std::cos(kS4K * x[1]),
                -kS4U0 * kS4K * std::cos(kS4K * x[0]) * std::sin(kS4K * x[1]), 0.0);
}

// S5: heavy elastic disc settling in a closed box [0, 1] x [0, 2].
CaseConfig s5Case(int n, double end) {
    CaseConfig c;
    c.name = "heavy_disc_settling";
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 2.0, 1.0};
    c.mesh.cubes = {2, 4, 1};
    c.mesh.cellsPerCube = n;
    c.fluid.density = 1.0;
    c.fluid.viscosity = 0.01;
    c.fluid.gravity = {0.0, -1.0, 0.0};
    c.fluid.viscousIntegration = ViscousIntegration::Explicit; // as cases/heavy_disc_settling.yaml says why
    SolidConfig disc;
    disc.name = "disc";
    disc.shape.kind = ShapeKind::Circle;
    disc.shape.center = {0.5, 1.5, 0.0};
    disc.shape.radius = 0.125;
    disc.material = {2.0, 10.0, 0.01};
    disc.particlesPerCell = {2, 2, 1};
    c.solids.push_back(disc);
    c.time.end = end;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = envDouble("CUBEFSI_S5_CFL", 0.5);
    // alpha = 0.1 ends in a CFL failure at t = 8.06, 0.2 at 10.76, 0.3 at 13.98 (docs/verification.md, S5).
    c.artificialViscosity = envDouble("CUBEFSI_S5_ALPHA", kS5Alpha);
    return test::withStudySwitches(c);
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
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const ConstFieldView rho = s.density.view(cube);
        const ConstFieldView mu = s.viscosity.view(cube);
        ConstFieldView u[3], uf[3];
        for (int a = 0; a < d; ++a) {
            u[a] = s.velocity.view(cube, a);
            uf[a] = s.faceVelocity.view(cube, a);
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
                            grad[a][b] = (u[a](i + di, j + dj, k + dk) - u[a](i - di, j - dj, k - dk)) / (2.0 * h);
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
                            const int ri = i + side * ea[0], rj = j + side * ea[1], rk = k + side * ea[2];
                            const int li = ri - ea[0], lj = rj - ea[1], lk = rk - ea[2];
                            const double muF = 0.5 * (mu(li, lj, lk) + mu(ri, rj, rk));
                            for (int m = 0; m < d; ++m) {
                                double tau = (u[m](ri, rj, rk) - u[m](li, lj, lk)) / h;
                                if (m == a) {
                                    tau *= 2.0;
                                } else {
                                    const int t[3] = {m == 0, m == 1, m == 2};
                                    tau += 0.25 / h *
                                           (u[a](ri + t[0], rj + t[1], rk + t[2]) - u[a](ri - t[0], rj - t[1], rk - t[2]) +
                                            u[a](li + t[0], lj + t[1], lk + t[2]) - u[a](li - t[0], lj - t[1], lk - t[2]));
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
    }
    double strainCells = 0.0, validCells = 0.0, extendedCells = 0.0;
    const Field& cellF = sim.solid()->deformationGradient();
    const Field& cellMask = sim.solid()->deformationMask();
    const double G = sim.config().solids.front().material.shearModulus;
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const ConstFieldView mask = cellMask.view(cube);
        const ConstFieldView phi = s.volumeFraction.view(cube);
        ConstFieldView F[9];
        for (int c = 0; c < d * d; ++c) {
            F[c] = cellF.view(cube, c);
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
    }
    double strain = 0.0;
    const ParticleContainer& particles = s.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const double G = sim.config().solids[static_cast<std::size_t>(set.bodies()[p])].material.shearModulus;
            double trB = 0.0; // tr(F F^T) = sum of F_rc^2 over the d x d block
            for (int r = 0; r < d; ++r) {
                for (int c = 0; c < d; ++c) {
                    const double F = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                    trB += F * F;
                }
            }
            strain += set.volume()[p] * 0.5 * G * (trB - d);
        }
    }
    return Energy{comm.sum(kinetic),     comm.sum(strain),     comm.sum(rate),
                  comm.sum(strainCells), comm.sum(validCells), comm.sum(extendedCells),
                  comm.sum(power),       comm.sum(kineticFaces)};
}

struct EnergyBudget {
    // t, kinetic, strain, dissipated, total, kinetic from U_f, dissipated and total with the scheme's power
    std::vector<std::array<double, 8>> rows;
    double maxRelativeDrift = 0.0;            // max |total - total(0)| / total(0)
    double timeOfMaxDrift = 0.0;
    double maxRelativeDriftFaces = 0.0;       // the same with the kinetic energy of U_f
    double maxRelativeDriftScheme = 0.0;      // the same with the scheme's viscous power
    double finalRelativeDrift = 0.0;
    double maxStepError = 0.0; // max over steps of |change of the total in one step| / total(0)
    double timeOfMaxStepError = 0.0;
    // Every step: t, kinetic, strain (particles), strain (cells), valid cells, extended cells.
    std::vector<std::array<double, 6>> stepRows;
    long long steps = 0;
};

// Runs S4 to `end`, evaluating the energies after every step into `budget`
// (filled as it goes, so a run that fails keeps what it had).
void runS4(Simulation& sim, const Comm& comm, double end, double sampleEvery, EnergyBudget& budget) {
    sim.setVelocity(s4Velocity);
    Energy e = energy(sim, comm);
    double dissipated = 0.0, dissipatedScheme = 0.0;
    double prevRate = e.dissipationRate, prevPower = e.schemePower;
    const double total0 = e.kinetic + e.strain;
    auto push = [&]() {
        const double total = e.kinetic + e.strain + dissipated;
        budget.rows.push_back({sim.state().time, e.kinetic, e.strain, dissipated, total, e.kineticFaces,
                               dissipatedScheme, e.kinetic + e.strain + dissipatedScheme});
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
            budget.stepRows.push_back(
                {sim.state().time, e.kinetic, e.strain, e.strainCells, e.validCells, e.extendedCells});
            if (std::abs(total - total0) / total0 > budget.maxRelativeDrift) {
                budget.maxRelativeDrift = std::abs(total - total0) / total0;
                budget.timeOfMaxDrift = sim.state().time;
            }
            const double totalFaces = e.kineticFaces + e.strain + dissipated;
            budget.maxRelativeDriftFaces = std::max(budget.maxRelativeDriftFaces, std::abs(totalFaces - total0) / total0);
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
    Simulation sim(s2Case(4, 8, 0.5), comm);
    const double area0 = sim.solid()->diagnostics().clippedMeshVolume;
    advanceTo(sim, 0.5, comm);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 c = d.bodies[0].centroid;
    const double areaChange = (d.clippedMeshVolume - area0) / area0;
    INFO("centroid (" << c[0] << ", " << c[1] << "), det F [" << d.detFMin << ", " << d.detFMax
                      << "], area change " << areaChange);
    CHECK(std::isfinite(c[0]));
    CHECK(d.detFMin >= 0.9);
    CHECK(d.detFMax <= 1.1);
    CHECK(c[0] < 0.6); // the primary vortex carries the disc clockwise: left ...
    CHECK(c[1] < 0.5); // ... and down
    CHECK(std::abs(areaChange) < 0.01);
}

TEST_CASE("S3 smoke: soft sphere in the lid cube, 16^3, 10 steps", "[solid][mpi][benchmarks]") {
    const Comm comm;
    CaseConfig c = s3Case(2, 8, 8.0);
    Simulation sim(c, comm);
    const double volume0 = sim.solid()->diagnostics().clippedMeshVolume;
    for (int n = 0; n < 10; ++n) {
        sim.step();
    }
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 x = d.bodies[0].centroid;
    const double volumeChange = (d.clippedMeshVolume - volume0) / volume0;
    INFO("t " << sim.state().time << ", centroid (" << x[0] << ", " << x[1] << ", " << x[2] << "), det F ["
              << d.detFMin << ", " << d.detFMax << "], volume change " << volumeChange);
    CHECK(sim.state().time > 0.0);
    CHECK(std::isfinite(x.norm()));
    CHECK(d.detFMin >= 0.9);
    CHECK(d.detFMax <= 1.1);
    CHECK(std::abs(volumeChange) < 0.01);
    CHECK(x[0] < 0.6); // the lid flow starts near the top, the return flow below pushes the sphere to -x
}

TEST_CASE("S4 smoke: disc in a Taylor-Green vortex, 32^2 to t = 0.1, energy budget within 5 %",
          "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s4Case(4, 8, 0.1), comm);
    EnergyBudget b;
    runS4(sim, comm, 0.1, 0.02, b);
    const auto& last = b.rows.back();
    INFO("kinetic " << b.rows.front()[1] << " -> " << last[1] << ", strain " << last[2] << ", dissipated " << last[3]
                    << ", max drift " << b.maxRelativeDrift);
    CHECK(b.rows.front()[1] > 0.0);
    CHECK(last[2] > 0.0); // the vortex strains the disc
    CHECK(b.maxRelativeDrift <= 0.05);
}

TEST_CASE("S5 smoke: heavy disc settling, 32 x 64 to t = 0.5", "[solid][mpi][benchmarks]") {
    const Comm comm;
    Simulation sim(s5Case(16, 0.5), comm);
    advanceTo(sim, 0.5, comm);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 c = d.bodies[0].centroid;
    const ParticleExtent e = particleExtent(sim, comm);
    INFO("centroid (" << c[0] << ", " << c[1] << "), velocity y " << d.bodies[0].meanVelocity[1] << ", det F ["
                      << d.detFMin << ", " << d.detFMax << "], particles outside " << e.outside);
    CHECK(std::isfinite(c[1]));
    CHECK(c[1] < 1.5 - 0.01);
    CHECK(d.bodies[0].meanVelocity[1] < 0.0);
    CHECK(std::abs(c[0] - 0.5) < 1e-6); // symmetric
    CHECK(e.outside == 0);
    CHECK(d.detFMin >= 0.9);
    CHECK(d.detFMax <= 1.1);
}

// Every rank runs the serial reference on its own one-rank communicator (not
// only rank 0): HaloExchanger draws its message tag from a process-wide
// counter, so building a Simulation on rank 0 alone would leave rank 0's
// counter ahead and make every later parallel Simulation in this process
// deadlock on mismatched tags. Kept last in the file all the same.
TEST_CASE("S3 smoke: 20 steps of the sphere in the lid cube do not depend on the rank count",
          "[solid][mpi][benchmarks]") {
    const Comm world;
    const CaseConfig c = s3Case(2, 8, 8.0);
    auto run = [&](const Comm& comm) {
        auto sim = std::make_unique<Simulation>(c, comm);
        for (int n = 0; n < 20; ++n) {
            sim->step();
        }
        return sim;
    };
    const auto parallel = run(world);
    std::vector<std::vector<double>> u;
    for (int a = 0; a < 3; ++a) {
        u.push_back(test::gatherCells(*parallel, parallel->state().velocity, a, world));
    }
    const SolidBodyDiagnostics body = parallel->solid()->diagnostics().bodies[0];
    MPI_Comm self;
    MPI_Comm_split(world.raw(), world.rank(), 0, &self);
    {
        const Comm one(self);
        const auto serial = run(one);
        double du = 0.0;
        for (int a = 0; a < 3; ++a) {
            const auto us = test::gatherCells(*serial, serial->state().velocity, a, one);
            for (std::size_t m = 0; m < us.size(); ++m) {
                du = std::max(du, std::abs(us[m] - u[static_cast<std::size_t>(a)][m]));
            }
        }
        const SolidBodyDiagnostics sb = serial->solid()->diagnostics().bodies[0];
        const double dc = (sb.centroid - body.centroid).norm();
        const double dv = (sb.meanVelocity - body.meanVelocity).norm();
        INFO("ranks " << world.size() << ": max |du| " << du << ", centroid " << dc << ", mean velocity " << dv
                      << ", t " << serial->state().time);
        CHECK(du <= 1e-10);
        CHECK(dc <= 1e-10);
        CHECK(dv <= 1e-10);
    }
    MPI_Comm_free(&self);
}

// ======================================================================
// Validation runs (scripts/validate.sh)
// ======================================================================

TEST_CASE("S2 soft disc in the lid cavity at 64^2, 128^2, 256^2", "[.validation][s2]") {
    const Comm comm;
    const std::string dir = reportDir();
    std::map<int, Trajectory> runs;
    for (const int cells : envSizes("CUBEFSI_S2_SIZES", {64, 128, 256})) {
        const double end = envDouble("CUBEFSI_S2_END_" + std::to_string(cells), envDouble("CUBEFSI_S2_END", 8.0));
        const int cubes = cells >= 256 ? 8 : 4;
        const std::string run = std::to_string(cells) + "^2 t=" + formatTime(end);
        Simulation sim(s2Case(cubes, cells / cubes, end), comm);
        const auto wall = std::chrono::steady_clock::now();
        SolidDiagnostics d = sim.solid()->diagnostics();
        const double area0 = d.clippedMeshVolume;
        double maxAreaChange = 0.0, minP01 = 1.0, maxP99 = 1.0, maxStress = 0.0;
        long long maxOutside = 0;
        std::ofstream csv;
        if (!dir.empty() && comm.isRoot()) {
            csv.open(dir + "/s2_centroid_" + std::to_string(cells) + ".csv");
            csv << "# cubefsi S2 soft disc in the lid cavity, " << cells << "^2; clipped area change relative to t = 0\n"
                << "t,x,y,area_change,detF_p01,detF_p99,max_sigma\n"
                << std::setprecision(10);
        }
        Trajectory path;
        auto sample = [&]() {
            d = sim.solid()->diagnostics();
            const Vec3 c = d.bodies[0].centroid;
            const double t = sim.state().time;
            const double dA = (d.clippedMeshVolume - area0) / area0;
            maxAreaChange = std::max(maxAreaChange, std::abs(dA));
            minP01 = std::min(minP01, d.detFP01);
            maxP99 = std::max(maxP99, d.detFP99);
            maxStress = std::max(maxStress, d.maxStress);
            maxOutside = std::max(maxOutside, d.detFOutside);
            path.push_back({t, c[0], c[1], 0.0});
            if (csv.is_open()) {
                csv << t << "," << c[0] << "," << c[1] << "," << dA << "," << d.detFP01 << "," << d.detFP99 << ","
                    << d.maxStress << "\n";
            }
            // Disc outlines at t = 2, 4, 6, 8.
            const double nearest = std::round(t / 2.0) * 2.0;
            if (nearest >= 2.0 && std::abs(t - nearest) < 1e-9) {
                const auto particles = gatherParticles(sim, comm, 0);
                if (comm.isRoot()) {
                    const int bins = static_cast<int>(std::lround(2.0 * M_PI * 0.2 / (0.5 * sim.state().grid().dx())));
                    std::ostringstream t0;
                    t0 << static_cast<int>(nearest);
                    if (!dir.empty()) {
                        std::ofstream shape(dir + "/s2_shape_" + std::to_string(cells) + "_t" + t0.str() + ".csv");
                        shape << "# cubefsi S2 " << cells << "^2 disc outline at t = " << nearest
                              << " (outermost particle per reference angle)\nx,y,theta_ref\n"
                              << std::setprecision(10);
                        for (const auto& r : outline(particles, 0.6, 0.5, bins)) {
                            shape << r[0] << "," << r[1] << "," << r[2] << "\n";
                        }
                    }
                }
            }
            if (comm.isRoot() && std::abs(t - std::round(t)) < 1e-9) {
                std::cout << "s2 " << cells << "^2 t " << t << " step " << sim.state().step << ": centroid (" << c[0]
                          << ", " << c[1] << "), area change " << dA << ", det F p01/p99 " << d.detFP01 << "/"
                          << d.detFP99 << ", wall " << seconds(wall) << " s" << std::endl;
            }
        };
        const bool ok = guarded(comm, sim, "s2", run, [&]() {
            sample();
            for (long long k = 1; sim.state().time < end - 1e-12; ++k) {
                advanceTo(sim, std::min(end, 0.02 * k), comm);
                sample();
            }
        });
        const double areaChange = (d.clippedMeshVolume - area0) / area0;
        const Vec3 c = d.bodies[0].centroid;
        record(comm, "s2", run, "wall seconds", seconds(wall));
        record(comm, "s2", run, "steps", static_cast<double>(sim.state().step));
        record(comm, "s2", run, "centroid x at end", c[0]);
        record(comm, "s2", run, "centroid y at end", c[1]);
        record(comm, "s2", run, "clipped area change at end", areaChange);
        record(comm, "s2", run, "max |clipped area change| over run", maxAreaChange);
        record(comm, "s2", run, "particle area / initial clipped mesh area", d.bodies[0].particleVolume / area0);
        record(comm, "s2", run, "det F p01 at end", d.detFP01);
        record(comm, "s2", run, "det F p99 at end", d.detFP99);
        record(comm, "s2", run, "min det F p01 over run", minP01);
        record(comm, "s2", run, "max det F p99 over run", maxP99);
        record(comm, "s2", run, "det F min at end", d.detFMin);
        record(comm, "s2", run, "det F max at end", d.detFMax);
        record(comm, "s2", run, "particles with det F outside [0.5; 2] at end", static_cast<double>(d.detFOutside));
        record(comm, "s2", run, "max particles with det F outside [0.5; 2] over run", static_cast<double>(maxOutside));
        record(comm, "s2", run, "max |sigma| over run", maxStress);
        record(comm, "s2", run, "overfull solid cell fraction at end", d.overfullFraction);
        record(comm, "s2", run, "unsupported particles at end", static_cast<double>(sim.solid()->unsupportedParticles()));
        runs[cells] = path;
        CHECK(ok);
        CHECK(std::isfinite(c[0]));
        if (cells == 128) {
            CHECK(maxAreaChange <= 0.01); // target: clipped area change <= 1 % at 128^2
        }
    }
    comparePaths(comm, "s2", runs, 64, 128, 2);
    comparePaths(comm, "s2", runs, 128, 256, 2);
}

TEST_CASE("S3 soft sphere in the lid cube at 32^3 and 64^3", "[.validation][s3]") {
    const Comm comm;
    const std::string dir = reportDir();
    std::map<int, Trajectory> runs;
    for (const int cells : envSizes("CUBEFSI_S3_SIZES", {32, 64})) {
        const double end = envDouble("CUBEFSI_S3_END_" + std::to_string(cells), envDouble("CUBEFSI_S3_END", 8.0));
        const std::string run = std::to_string(cells) + "^3 t=" + formatTime(end);
        Simulation sim(s3Case(4, cells / 4, end), comm);
        const auto wall = std::chrono::steady_clock::now();
        SolidDiagnostics d = sim.solid()->diagnostics();
        const double volume0 = d.clippedMeshVolume;
        double maxVolumeChange = 0.0, minP01 = 1.0, maxP99 = 1.0, maxStress = 0.0;
        long long maxOutside = 0;
        std::ofstream csv;
        if (!dir.empty() && comm.isRoot()) {
            csv.open(dir + "/s3_centroid_" + std::to_string(cells) + ".csv");
            csv << "# cubefsi S3 soft sphere in the lid cube, " << cells << "^3; clipped volume change relative to t = 0\n"
                << "t,x,y,z,volume_change,detF_p01,detF_p99,max_sigma\n"
                << std::setprecision(10);
        }
        Trajectory path;
        auto sample = [&]() {
            d = sim.solid()->diagnostics();
            const Vec3 c = d.bodies[0].centroid;
            const double t = sim.state().time;
            const double dV = (d.clippedMeshVolume - volume0) / volume0;
            maxVolumeChange = std::max(maxVolumeChange, std::abs(dV));
            minP01 = std::min(minP01, d.detFP01);
            maxP99 = std::max(maxP99, d.detFP99);
            maxStress = std::max(maxStress, d.maxStress);
            maxOutside = std::max(maxOutside, d.detFOutside);
            path.push_back({t, c[0], c[1], c[2]});
            if (csv.is_open()) {
                csv << t << "," << c[0] << "," << c[1] << "," << c[2] << "," << dV << "," << d.detFP01 << ","
                    << d.detFP99 << "," << d.maxStress << "\n"
                    << std::flush;
            }
            if (comm.isRoot() && std::abs(t * 4.0 - std::round(t * 4.0)) < 1e-9) {
                std::cout << "s3 " << cells << "^3 t " << t << " step " << sim.state().step << ": centroid (" << c[0]
                          << ", " << c[1] << ", " << c[2] << "), volume change " << dV << ", det F p01/p99 "
                          << d.detFP01 << "/" << d.detFP99 << ", wall " << seconds(wall) << " s" << std::endl;
            }
        };
        const bool ok = guarded(comm, sim, "s3", run, [&]() {
            sample();
            for (long long k = 1; sim.state().time < end - 1e-12; ++k) {
                advanceTo(sim, std::min(end, 0.02 * k), comm);
                sample();
            }
        });
        const double volumeChange = (d.clippedMeshVolume - volume0) / volume0;
        const Vec3 c = d.bodies[0].centroid;
        record(comm, "s3", run, "wall seconds", seconds(wall));
        record(comm, "s3", run, "steps", static_cast<double>(sim.state().step));
        record(comm, "s3", run, "centroid x at end", c[0]);
        record(comm, "s3", run, "centroid y at end", c[1]);
        record(comm, "s3", run, "centroid z at end", c[2]);
        record(comm, "s3", run, "clipped volume change at end", volumeChange);
        record(comm, "s3", run, "max |clipped volume change| over run", maxVolumeChange);
        record(comm, "s3", run, "min det F p01 over run", minP01);
        record(comm, "s3", run, "max det F p99 over run", maxP99);
        record(comm, "s3", run, "det F min at end", d.detFMin);
        record(comm, "s3", run, "det F max at end", d.detFMax);
        record(comm, "s3", run, "max particles with det F outside [0.5; 2] over run", static_cast<double>(maxOutside));
        record(comm, "s3", run, "max |sigma| over run", maxStress);
        runs[cells] = path;
        CHECK(ok);
        CHECK(std::isfinite(c[0]));
        CHECK(maxVolumeChange <= 0.01); // target: volume change <= 1 %
    }
    comparePaths(comm, "s3", runs, 32, 64, 3);
}

TEST_CASE("S4 soft disc in a Taylor-Green vortex at 128^2: energy budget", "[.validation][s4]") {
    const Comm comm;
    const double end = envDouble("CUBEFSI_S4_END", 1.0);
    const int cells = static_cast<int>(envDouble("CUBEFSI_S4_CELLS", 128)); // study only; the benchmark is 128
    CaseConfig c = s4Case(4, cells / 4, end);
    c.time.cfl = envDouble("CUBEFSI_S4_CFL", c.time.cfl);                 // study only
    std::string run = std::to_string(cells) + "^2 t=" + formatTime(end);
    if (c.time.cfl != 0.5) {
        run += " cfl=" + formatTime(c.time.cfl);
    }
    Simulation sim(c, comm);
    const auto wall = std::chrono::steady_clock::now();
    const double area0 = sim.solid()->diagnostics().clippedMeshVolume;
    EnergyBudget b;
    const bool ok = guarded(comm, sim, "s4", run, [&]() { runS4(sim, comm, end, 0.01, b); });
    const SolidDiagnostics d = sim.solid()->diagnostics();
    if (const std::string dir = reportDir(); !dir.empty() && comm.isRoot()) {
        std::ofstream csv(dir + "/s4_energy_" + std::to_string(cells) +
                          (c.time.cfl != 0.5 ? "_cfl" + formatTime(c.time.cfl) : std::string()) + ".csv");
        csv << "# cubefsi S4 disc in a Taylor-Green vortex, " << cells
            << "^2; dissipated = trapezoid integral of sum 2 mu D:D V (central differences of cell u); "
               "dissipated_scheme = the same of the scheme's viscous power -sum u . (div tau) V\n"
            << "t,kinetic,strain,dissipated,total,kinetic_faces,dissipated_scheme,total_scheme\n"
            << std::setprecision(12);
        for (const auto& r : b.rows) {
            csv << r[0] << "," << r[1] << "," << r[2] << "," << r[3] << "," << r[4] << "," << r[5] << "," << r[6]
                << "," << r[7] << "\n";
        }
        std::ofstream steps(dir + "/s4_steps_" + std::to_string(cells) +
                            (c.time.cfl != 0.5 ? "_cfl" + formatTime(c.time.cfl) : std::string()) + ".csv");
        steps << "# cubefsi S4, every step: the strain energy of the particles and of the cells' F, and the "
                 "cells whose F is computed (valid) or extended\n"
              << "t,kinetic,strain_particles,strain_cells,valid_cells,extended_cells\n"
              << std::setprecision(12);
        for (const auto& r : b.stepRows) {
            steps << r[0] << "," << r[1] << "," << r[2] << "," << r[3] << "," << r[4] << "," << r[5] << "\n";
        }
    }
    double maxStrain = 0.0, tMaxStrain = 0.0;
    for (const auto& r : b.rows) {
        if (r[2] > maxStrain) {
            maxStrain = r[2];
            tMaxStrain = r[0];
        }
    }
    const auto& first = b.rows.front();
    const auto& last = b.rows.back();
    record(comm, "s4", run, "wall seconds", seconds(wall));
    record(comm, "s4", run, "steps", static_cast<double>(b.steps));
    record(comm, "s4", run, "initial kinetic energy", first[1]);
    record(comm, "s4", run, "kinetic energy at end", last[1]);
    record(comm, "s4", run, "strain energy at end", last[2]);
    record(comm, "s4", run, "max strain energy", maxStrain);
    record(comm, "s4", run, "time of max strain energy", tMaxStrain);
    record(comm, "s4", run, "dissipated energy at end", last[3]);
    record(comm, "s4", run, "total energy at end / initial", last[4] / first[4]);
    record(comm, "s4", run, "max |total - initial| / initial (every step)", b.maxRelativeDrift);
    record(comm, "s4", run, "time of the max energy drift", b.timeOfMaxDrift);
    record(comm, "s4", run, "max one-step change of the total / initial", b.maxStepError);
    record(comm, "s4", run, "time of the max one-step change", b.timeOfMaxStepError);
    record(comm, "s4", run, "max |total with KE(faces) - initial| / initial", b.maxRelativeDriftFaces);
    record(comm, "s4", run, "max |total with the scheme's viscous power - initial| / initial",
           b.maxRelativeDriftScheme);
    double maxFaceGap = 0.0; // max |kinetic(cells) - kinetic(faces)| / initial kinetic
    for (const auto& r : b.rows) {
        maxFaceGap = std::max(maxFaceGap, std::abs(r[1] - r[5]) / first[1]);
    }
    record(comm, "s4", run, "max |KE(cells) - KE(faces)| / initial KE", maxFaceGap);
    record(comm, "s4", run, "clipped area change at end", (d.clippedMeshVolume - area0) / area0);
    record(comm, "s4", run, "det F min at end", d.detFMin);
    record(comm, "s4", run, "det F max at end", d.detFMax);
    CHECK(ok);
    // Target: the sum stays within 2 %, with the dissipation the scheme applies
    // (its viscous power -sum u.(div tau) V): 1.4 % with the cell transfer of
    // the stress (default), 10.9 % with the face transfer. The same sum with
    // the dissipation estimated by central differences, 2 mu D:D, misses what
    // the thin shear layers at the disc's rim dissipate (4.3 % at 128^2, 1.5 %
    // at 256^2; face transfer 2.8 %): a looser guard (docs/verification.md, S4).
    CHECK(b.maxRelativeDriftScheme <= 0.02);
    CHECK(b.maxRelativeDrift <= 0.05);
}

TEST_CASE("S5 heavy elastic disc settling at 64 x 128", "[.validation][s5]") {
    const Comm comm;
    const double end = envDouble("CUBEFSI_S5_END", 24.0);
    const int n = 32; // 2 x 4 cubes of 32^2: 64 x 128 cells
    const std::string run = "64x128";
    Simulation sim(s5Case(n, end), comm);
    const auto wall = std::chrono::steady_clock::now();
    SolidDiagnostics d = sim.solid()->diagnostics();
    const double volume0 = d.clippedMeshVolume;
    const double h = sim.state().grid().dx();
    double maxVolumeChange = 0.0, maxSpeed = 0.0, lowest = 1e300, restSince = -1.0, minDetF = 1.0, maxDetF = 1.0;
    long long maxOutside = 0, maxAtWall = 0, maxDetFOutside = 0;
    std::ofstream csv;
    if (const std::string dir = reportDir(); !dir.empty() && comm.isRoot()) {
        csv.open(dir + "/s5_centroid_64.csv");
        csv << "# cubefsi S5 heavy disc settling, 64 x 128; volume change (clipped) relative to t = 0; lowest = min particle y\n"
            << "t,x,y,vx,vy,volume_change,lowest_y,detF_min,detF_max\n"
            << std::setprecision(10);
    }
    bool resting = false;
    auto sample = [&]() {
        d = sim.solid()->diagnostics();
        const ParticleExtent e = particleExtent(sim, comm);
        const Vec3 c = d.bodies[0].centroid;
        const Vec3 v = d.bodies[0].meanVelocity;
        const double t = sim.state().time;
        const double dV = (d.clippedMeshVolume - volume0) / volume0;
        maxVolumeChange = std::max(maxVolumeChange, std::abs(dV));
        maxSpeed = std::max(maxSpeed, v.norm());
        lowest = std::min(lowest, e.lo[1]);
        maxOutside = std::max(maxOutside, e.outside);
        maxAtWall = std::max(maxAtWall, e.atLowWallY);
        maxDetFOutside = std::max(maxDetFOutside, d.detFOutside);
        minDetF = std::min(minDetF, d.detFMin);
        maxDetF = std::max(maxDetF, d.detFMax);
        if (csv.is_open()) {
            csv << t << "," << c[0] << "," << c[1] << "," << v[0] << "," << v[1] << "," << dV << "," << e.lo[1] << ","
                << d.detFMin << "," << d.detFMax << "\n"
                << std::flush;
        }
        // At rest: it has moved, and its mean speed stayed below 1e-3 for 0.5.
        if (v.norm() < 1e-3 && c[1] < 1.0) {
            restSince = restSince < 0.0 ? t : restSince;
        } else {
            restSince = -1.0;
        }
        resting = restSince >= 0.0 && t - restSince >= 0.5;
        if (comm.isRoot() && std::abs(t * 2.0 - std::round(t * 2.0)) < 1e-9) {
            std::cout << "s5 t " << t << " step " << sim.state().step << ": centroid (" << c[0] << ", " << c[1]
                      << "), v (" << v[0] << ", " << v[1] << "), lowest particle y " << e.lo[1]
                      << ", volume change " << dV << ", det F [" << d.detFMin << ", " << d.detFMax << "], wall "
                      << seconds(wall) << " s" << std::endl;
        }
    };
    const bool ok = guarded(comm, sim, "s5", run, [&]() {
        sample();
        for (long long k = 1; sim.state().time < end - 1e-12 && !resting; ++k) {
            advanceTo(sim, std::min(end, 0.02 * k), comm);
            sample();
        }
    });
    const double volumeChange = (d.clippedMeshVolume - volume0) / volume0;
    const Vec3 c = d.bodies[0].centroid;
    const ParticleExtent e = particleExtent(sim, comm);
    record(comm, "s5", run, "wall seconds", seconds(wall));
    record(comm, "s5", run, "steps", static_cast<double>(sim.state().step));
    record(comm, "s5", run, "end time", sim.state().time);
    record(comm, "s5", run, "came to rest (|v| < 1e-3 for 0.5)", resting ? 1.0 : 0.0);
    record(comm, "s5", run, "centroid y at end", c[1]);
    record(comm, "s5", run, "centroid x at end", c[0]);
    record(comm, "s5", run, "max mean speed", maxSpeed);
    record(comm, "s5", run, "mean speed at end", d.bodies[0].meanVelocity.norm());
    record(comm, "s5", run, "clipped volume change at end", volumeChange);
    record(comm, "s5", run, "max |clipped volume change| over run", maxVolumeChange);
    record(comm, "s5", run, "lowest particle y over run", lowest);
    record(comm, "s5", run, "lowest particle y at end (cells)", e.lo[1] / h);
    record(comm, "s5", run, "max particles outside the box", static_cast<double>(maxOutside));
    record(comm, "s5", run, "max particles held at y = 0 by the clamp", static_cast<double>(maxAtWall));
    record(comm, "s5", run, "min det F over run", minDetF);
    record(comm, "s5", run, "max det F over run", maxDetF);
    record(comm, "s5", run, "max particles with det F outside [0.5; 2]", static_cast<double>(maxDetFOutside));
    CHECK(ok);
    CHECK(std::isfinite(c[1]));
    CHECK(maxVolumeChange <= 0.01); // target: clipped volume change <= 1 %
    CHECK(lowest >= 0.0);           // no particle below y = 0
    CHECK(maxOutside == 0);
    CHECK(resting); // target: comes to rest at the bottom
}
