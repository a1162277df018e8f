// The implicit viscous solve (core/fluid/ViscousSolver):
//   - a manufactured solution of (rho/dt) u_m - theta div(c mu grad u_m) = f_m
//     with variable rho and mu (c = 2 along m), walls carrying the exact
//     values, or a periodic axis: second-order convergence in 2D and 3D;
//   - the homogeneous rule of each component (velocityComponentBoundary) is
//     the ghost rule BoundaryFill applies to the velocity, for every face type;
//   - the same solution bit for bit on any rank count (against a serial solve).
#include "core/base/Comm.hpp"
#include "core/fluid/ViscousSolver.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CellLoops.hpp"
#include "cube/HaloExchanger.hpp"
#include "cube/Partition.hpp"
#include "tests/support/SerialReference.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <vector>

using namespace cubefsi;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTheta = 0.5;
// dt mu / h^2 of 1-7: the regime of the semi-implicit step (dt far above the
// explicit bound), where diffusion, not rho / dt, sets the error. (A run
// with a step 1000 times smaller is solved by sweeps alone: see below.)
double kDt = 1.0;

struct Exact {
    int dim;
    bool periodicX;
    // u_m = sin(k . x + phase_m); k_x a whole number of periods when x is periodic.
    Vec3 k() const {
        return Vec3(periodicX ? 2.0 * kPi : 1.3 * kPi, 0.7 * kPi, dim == 3 ? 1.1 * kPi : 0.0);
    }
    double u(int m, const Vec3& x) const { return std::sin(k().dot(x) + 0.4 * m); }
    double mu(const Vec3& x) const {
        const double z = dim == 3 ? std::cos(kPi * x[2]) : 1.0;
        return 0.02 * (1.0 + 0.5 * std::sin(2 * kPi * x[0]) * std::sin(2 * kPi * x[1]) * z);
    }
    Vec3 gradMu(const Vec3& x) const {
        const double z = dim == 3 ? std::cos(kPi * x[2]) : 1.0;
        const double dz = dim == 3 ? -kPi * std::sin(kPi * x[2]) : 0.0;
        const double sx = std::sin(2 * kPi * x[0]), sy = std::sin(2 * kPi * x[1]);
        return 0.01 * Vec3(2 * kPi * std::cos(2 * kPi * x[0]) * sy * z,
                           2 * kPi * sx * std::cos(2 * kPi * x[1]) * z, sx * sy * dz);
    }
    double rho(const Vec3& x) const { return 1.0 + 0.5 * x[1]; }
    double rhs(int m, const Vec3& x) const {
        const Vec3 kk = k();
        const double phase = kk.dot(x) + 0.4 * m;
        const Vec3 g = gradMu(x);
        double div = 0.0;
        for (int a = 0; a < dim; ++a) {
            const double c = a == m ? 2.0 : 1.0;
            div += c * (g[a] * kk[a] * std::cos(phase) - mu(x) * kk[a] * kk[a] * std::sin(phase));
        }
        return rho(x) / kDt * u(m, x) - kTheta * div;
    }
};

struct Setup {
    Setup(int dim, int cells, int n, bool periodicX, const Comm& c)
        : comm(c), exact{dim, periodicX},
          grid(dim, Int3{cells / n, cells / n, dim == 3 ? cells / n : 1}, n, Vec3::Zero(),
               1.0 / cells, {periodicX, false, false}),
          part(Partition::build(grid, comm)), layout{dim, n, 2}, halo(grid, part, comm, layout, 2),
          fill(grid, part, faces(dim, periodicX)), u("u", layout, part.numMyCubes(), dim),
          rhs("rhs", layout, part.numMyCubes(), dim), rho("rho", layout, part.numMyCubes()),
          mu("mu", layout, part.numMyCubes()) {
        for (int f = 0; f < 2 * dim; ++f) {
            if (fill.face(f).type == FaceType::Wall) {
                fill.setProfile(f, [this](const Vec3& x, double) {
                    return Vec3(exact.u(0, x), exact.u(1, x), exact.dim == 3 ? exact.u(2, x) : 0.0);
                });
            }
        }
        // rho and mu at the cell centres, ghosts included (as the mixture's are).
        const int g = layout.ghost;
        forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
            const int lc = cube.local;
            const Vec3& lo = cube.lo;
            for (int k = -layout.gz(); k < layout.nz() + layout.gz(); ++k) {
                for (int j = -g; j < n + g; ++j) {
                    for (int i = -g; i < n + g; ++i) {
                        const Vec3 x =
                            lo + grid.dx() * Vec3(i + 0.5, j + 0.5, dim == 3 ? k + 0.5 : 0.0);
                        rho.view(lc)(i, j, k) = exact.rho(x);
                        mu.view(lc)(i, j, k) = exact.mu(x);
                        for (int m = 0; m < dim; ++m) {
                            rhs.view(lc, m)(i, j, k) = exact.rhs(m, x);
                        }
                    }
                }
            }
        });
        u.fill(0.0);
        halo.exchange(u);
        fill.fillVector(u);
    }

    static std::array<FaceBoundary, kNumFaces> faces(int dim, bool periodicX) {
        std::array<FaceBoundary, kNumFaces> f{};
        for (int face = 0; face < 2 * dim; ++face) {
            f[static_cast<std::size_t>(face)].type =
                periodicX && face < 2 ? FaceType::Periodic : FaceType::Wall;
        }
        return f;
    }

    ViscousStats solve() {
        ViscousSolver solver(grid, part, comm, fill, PoissonConfig{}, 1e-12, kTheta);
        solver.setCoefficients(rho, mu, kDt);
        return solver.solve(u, rhs);
    }

    // Max over cells and components of |u - u_exact|.
    double maxError() const {
        double worst = 0.0;
        const int n = layout.n;
        forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
            const int lc = cube.local;
            const Vec3& lo = cube.lo;
            for (int k = 0; k < layout.nz(); ++k) {
                for (int j = 0; j < n; ++j) {
                    for (int i = 0; i < n; ++i) {
                        const Vec3 x = lo + grid.dx() * Vec3(i + 0.5, j + 0.5,
                                                             layout.dim == 3 ? k + 0.5 : 0.0);
                        for (int m = 0; m < layout.dim; ++m) {
                            worst =
                                std::max(worst, std::abs(u.view(lc, m)(i, j, k) - exact.u(m, x)));
                        }
                    }
                }
            }
        });
        return comm.max(worst);
    }

    // u in global cube order, interior cells, component-major per cube.
    std::vector<double> gathered() const {
        const CubeLayout& L = layout;
        const std::size_t perCube = static_cast<std::size_t>(L.n) * L.n * L.nz() * L.dim;
        std::vector<double> local(perCube * static_cast<std::size_t>(grid.numCubes()), 0.0);
        forEachOwnedCube(grid, part, [&](const OwnedCube& cube) {
            std::size_t at = perCube * static_cast<std::size_t>(cube.id);
            for (int m = 0; m < L.dim; ++m) {
                for (int k = 0; k < L.nz(); ++k) {
                    for (int j = 0; j < L.n; ++j) {
                        for (int i = 0; i < L.n; ++i) {
                            local[at++] = u.view(cube.local, m)(i, j, k);
                        }
                    }
                }
            }
        });
        std::vector<double> global(local.size());
        MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE,
                      MPI_SUM, comm.raw());
        return global;
    }

    Comm comm;
    Exact exact;
    CubeGrid grid;
    Partition part;
    CubeLayout layout;
    HaloExchanger halo;
    BoundaryFill fill;
    Field u, rhs, rho, mu;
};

} // namespace

TEST_CASE("Viscous solve: manufactured solution converges at second order", "[viscous][mpi]") {
    const Comm comm;
    for (int dim : {2, 3}) {
        for (bool periodicX : {false, true}) {
            INFO("dimension " << dim << (periodicX ? ", x periodic" : ", walls"));
            const int coarse = dim == 3 ? 16 : 32;
            Setup a(dim, coarse, 8, periodicX, comm);
            const ViscousStats sa = a.solve();
            Setup b(dim, 2 * coarse, 8, periodicX, comm);
            const ViscousStats sb = b.solve();
            const double ea = a.maxError();
            const double eb = b.maxError();
            if (comm.isRoot()) {
                std::printf("viscous %dD %s: max error %.3e / %.3e, order %.2f, V-cycles %d / %d\n",
                            dim, periodicX ? "periodic x" : "walls", ea, eb, std::log2(ea / eb),
                            sa.iterations, sb.iterations);
            }
            // The wall cells' ghost mirror costs a little of the order at
            // these sizes (1.89 / 1.90 measured with walls, 2.00 periodic).
            CHECK(std::log2(ea / eb) > (periodicX ? 1.95 : 1.85));
            CHECK(eb < (dim == 2 ? 1e-3
                                 : 2.5e-3)); // measured 4.7e-4 / 5.0e-4 (2D), 1.9e-3 / 2.0e-3 (3D)
            CHECK(sb.relativeResidual <= 1e-12);
            // From a zero guess to 1e-12: measured 11-12 V-cycles per component.
            CHECK(sb.iterations <= 13 * dim);
        }
    }
}

TEST_CASE("Viscous solve: each component's homogeneous rule is the velocity's ghost rule",
          "[viscous]") {
    const Comm self(MPI_COMM_SELF);
    for (int dim : {2, 3}) {
        for (FaceType type :
             {FaceType::Wall, FaceType::Slip, FaceType::Inflow, FaceType::Outflow}) {
            const CubeGrid grid(dim, Int3{1, 1, 1}, 4, Vec3::Zero(), 0.25, {false, false, false});
            const Partition part(grid, std::vector<int>{0}, 1, 0);
            std::array<FaceBoundary, kNumFaces> faces{};
            for (auto& f : faces) {
                f.type = type; // zero velocity: the inhomogeneous rule is the homogeneous one
            }
            const BoundaryFill fill(grid, part, faces);
            const CubeLayout L{dim, 4, 2};
            Field u("u", L, 1, dim);
            for (std::size_t n = 0; n < u.data().size(); ++n) {
                u.data()[n] = 1.0 + 0.01 * static_cast<double>(n % 97);
            }
            fill.fillVector(u);
            for (int m = 0; m < dim; ++m) {
                Field s("s", L, 1, 1);
                std::copy(u.block(0, m), u.block(0, m) + L.blockSize(), s.block(0));
                fill.fillScalar(s, velocityComponentBoundary(m));
                INFO("dimension " << dim << ", face type " << static_cast<int>(type)
                                  << ", component " << m);
                CHECK(std::equal(s.block(0), s.block(0) + L.blockSize(), u.block(0, m)));
            }
        }
    }
}

TEST_CASE("Viscous solve: the same solution on any rank count", "[viscous][mpi]") {
    const Comm world;
    for (int dim : {2, 3}) {
        for (double dt : {1.0, 1e-3}) { // V-cycles; red-black sweeps alone
            kDt = dt;
            INFO("dimension " << dim << ", dt " << dt);
            struct Result {
                int iterations;
                std::vector<double> solution;
                double maxError;
            };
            const auto [parallel, serial] = test::parallelAndSerial(world, [&](const Comm& comm) {
                Setup setup(dim, dim == 3 ? 16 : 32, 8, false, comm);
                const ViscousStats stats = setup.solve();
                return Result{stats.iterations, setup.gathered(), setup.maxError()};
            });
            CHECK(serial.iterations == parallel.iterations);
            CHECK(serial.solution == parallel.solution);
            if (dt < 1.0) {
                // mu dt / (rho h^2) ~ 0.02: the sweeps converge in a few pairs, and
                // the error is the wall cells' (the ghost mirror), O(mu dt / rho).
                if (world.isRoot()) {
                    std::printf("viscous %dD dt 1e-3: max error %.3e, iterations %d\n", dim,
                                parallel.maxError, parallel.iterations);
                }
                CHECK(parallel.iterations <= 6 * dim);
                CHECK(parallel.maxError <
                      (dim == 2 ? 1.5e-4 : 2.5e-4)); // measured 7.2e-5 (2D), 1.2e-4 (3D)
            }
        }
    }
    kDt = 1.0;
}
