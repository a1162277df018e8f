// The solid model's kinematics and statics: F from the reference map is
// exact for affine maps (rigid rotation -> F = R, det F = 1, sigma = 0;
// a uniform stretch -> the expected B and sigma; in 2D and 3D) and is kept
// only inside the volume-change band of DeformationGradient, a stress-free
// disc at rest stays at rest, a short disc-in-cavity run does not depend on
// the rank count, bodies in contact do not mix their reference maps, and
// both stress transfers (faces, cells) carry a uniform stress exactly, the
// cell transfer without forcing the odd-even velocity mode.
#include "core/solid/DeformationGradient.hpp"
#include "cube/CellLoops.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/ParticleTestUtil.hpp"
#include "tests/support/SerialReference.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

// cases/soft_disc_cavity.yaml (the disc of radius 0.2 at (0.6, 0.5), G 0.1)
// with n^2 cells per cube and lid speed `lid` (1 in the case), to t = 1.
CaseConfig discCase(double lid, int n, const std::vector<std::string>& more = {}) {
    std::vector<std::string> settings = {"mesh.cells_per_cube=" + std::to_string(n), "time.end=1",
                                         "boundary.y_hi.velocity=[" + test::exactText(lid) + ",0]"};
    settings.insert(settings.end(), more.begin(), more.end());
    return test::loadCaseFile("soft_disc_cavity.yaml", settings);
}

// The disc at rest on 64^2 cells with the given stress transfer.
CaseConfig discWithTransfer(StressTransfer transfer) {
    return discCase(0.0, 16,
                    {std::string("solid_model.stress_transfer=") +
                     (transfer == StressTransfer::Cells ? "cells" : "faces")});
}

// Replaces every particle's reference map by X = A^-1 (x - c) + c, so F = A.
void setAffineReferenceMap(Simulation& sim, const Eigen::Matrix2d& A) {
    const Eigen::Matrix2d inv = A.inverse();
    test::forEachParticle(sim.state().particles, [&](ParticleSet& set, std::size_t p) {
        const Eigen::Vector2d X = inv * Eigen::Vector2d(set.x(0)[p] - 0.6, set.x(1)[p] - 0.5);
        set.refMap(0)[p] = X[0] + 0.6;
        set.refMap(1)[p] = X[1] + 0.5;
    });
    sim.solid()->update();
}

// Max over particles of |F_p - A| and |sigma_p - G (A A^T - I)|, all 3 x 3
// components (in 2D, A(2, 2) = 1: F_zz = 1 and sigma_zz = 0).
std::pair<double, double> affineErrors(const Simulation& sim, const Eigen::Matrix3d& A, double G,
                                       const Comm& comm) {
    const Eigen::Matrix3d sigma = G * (A * A.transpose() - Eigen::Matrix3d::Identity());
    const int components[3][3] = {
        {SigmaXX, SigmaXY, SigmaZX}, {SigmaXY, SigmaYY, SigmaYZ}, {SigmaZX, SigmaYZ, SigmaZZ}};
    double errF = 0.0;
    double errS = 0.0;
    test::forEachParticle(sim.state().particles, [&](const ParticleSet& set, std::size_t p) {
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c) {
                errF = std::max(
                    errF, std::abs(set.defGrad(ParticleSet::defGradIndex(r, c))[p] - A(r, c)));
                errS = std::max(errS, std::abs(set.sigma(components[r][c])[p] - sigma(r, c)));
            }
        }
    });
    return {comm.max(errF), comm.max(errS)};
}

// A 2D map as the 3 x 3 matrix affineErrors compares with.
Eigen::Matrix3d in3d(const Eigen::Matrix2d& A) {
    Eigen::Matrix3d A3 = Eigen::Matrix3d::Identity();
    A3.block<2, 2>(0, 0) = A;
    return A3;
}

// The face stresses against a uniform particle stress sigma: the largest
// error on faces whose two cells are full of solid (phi = 1), the largest
// value on faces whose two cells hold none, and the number of full faces.
struct FaceStressCheck {
    double fullError = 0.0, emptyValue = 0.0;
    double fullFaces = 0.0;
};
FaceStressCheck faceStressAgainst(const Simulation& sim, const Eigen::Matrix2d& sigma,
                                  const Comm& comm) {
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    FaceStressCheck r;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView phi = s.volumeFraction.view(cube.local);
        for (int a = 0; a < 2; ++a) {
            const int di = a == 0, dj = a == 1;
            for (int m = 0; m < 2; ++m) {
                const ConstFieldView f = s.solidStress.view(cube.local, a * 2 + m);
                // Faces 0..n along a: the cube's momentum balance reads all of them.
                for (int j = 0; j < L.n + dj; ++j) {
                    for (int i = 0; i < L.n + di; ++i) {
                        const double lo = phi(i - di, j - dj), hi = phi(i, j);
                        if (std::min(lo, hi) >= 1.0 - 1e-12) {
                            r.fullError = std::max(r.fullError, std::abs(f(i, j) - sigma(a, m)));
                            r.fullFaces += 1.0;
                        } else if (std::max(lo, hi) == 0.0) {
                            r.emptyValue = std::max(r.emptyValue, std::abs(f(i, j)));
                        }
                    }
                }
            }
        }
    });
    return {comm.max(r.fullError), comm.max(r.emptyValue), comm.sum(r.fullFaces)};
}

// The solid force sum_a (sigma_f(c + e_a) - sigma_f(c)) / h per cell and
// component m, projected on the odd-even mode (-1)^(i+j): the projection and
// the sum of the magnitudes it is made of.
std::pair<double, double> oddEvenForce(const Simulation& sim, int m, const Comm& comm) {
    const SimulationState& s = sim.state();
    const CubeLayout& L = s.layout();
    double projection = 0.0, magnitude = 0.0;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        const Int3 o = s.grid().cellOrigin(cube.id);
        for (int j = 0; j < L.n; ++j) {
            for (int i = 0; i < L.n; ++i) {
                double f = 0.0;
                for (int a = 0; a < 2; ++a) {
                    const ConstFieldView sf = s.solidStress.view(cube.local, a * 2 + m);
                    f += sf(i + (a == 0), j + (a == 1)) - sf(i, j);
                }
                projection += ((o[0] + i + o[1] + j) % 2 == 0 ? 1.0 : -1.0) * f;
                magnitude += std::abs(f);
            }
        }
    });
    return {comm.sum(projection), comm.sum(magnitude)};
}

} // namespace

TEST_CASE("F from the reference map is exact for a rigid rotation and a stretch", "[solid][mpi]") {
    const Comm comm;
    CaseConfig c = discCase(0.0, 16);
    Simulation sim(c, comm);
    const double angle = 0.7;
    Eigen::Matrix2d R;
    R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    setAffineReferenceMap(sim, R);
    auto [errF, errS] = affineErrors(sim, in3d(R), 0.1, comm);
    CHECK(errF < 1e-12);
    CHECK(errS < 1e-12);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    CHECK(d.detFMin == Approx(1.0).margin(1e-12));
    CHECK(d.detFMax == Approx(1.0).margin(1e-12));
    CHECK(sim.solid()->unsupportedParticles() == 0);

    Eigen::Matrix2d stretch;
    stretch << 1.2, 0.0, 0.0, 1.0 / 1.2;
    setAffineReferenceMap(sim, stretch);
    std::tie(errF, errS) = affineErrors(sim, in3d(stretch), 0.1, comm);
    CHECK(errF < 1e-12);
    CHECK(errS < 1e-12);
}

TEST_CASE("A cell's F is kept only inside the volume-change band 1/1.5 < det F < 1.5",
          "[solid][mpi]") {
    // The mixture is incompressible, so a cell whose reconstructed F changes
    // the volume by more than the band is a failed reconstruction and is
    // discarded; an affine map just inside the band is still exact.
    const Comm comm;
    Simulation sim(discCase(0.0, 16), comm);
    const double k = DeformationGradient::kMaxCellVolumeChange;
    auto countMask = [&](double value) {
        const Field& mask = sim.solid()->cellDeformation()->mask();
        const CubeLayout& L = sim.state().layout();
        double n = 0.0;
        forEachOwnedCube(sim.state().grid(), sim.state().partition(), [&](const OwnedCube& cube) {
            const ConstFieldView m = mask.view(cube.local);
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    n += m(i, j) == value ? 1.0 : 0.0;
                }
            }
        });
        return comm.sum(n);
    };
    // A sheared stretch with det A = J.
    auto mapWithVolumeChange = [&](double J) {
        Eigen::Matrix2d A;
        A << J, 0.3, 0.0, 1.0;
        setAffineReferenceMap(sim, A);
        return A;
    };
    for (const double J : {1.0 / (0.99 * k), 0.99 * k}) {
        INFO("det F " << J);
        const Eigen::Matrix2d A = mapWithVolumeChange(J);
        const auto [errF, errS] = affineErrors(sim, in3d(A), 0.1, comm);
        CHECK(errF < 1e-12);
        CHECK(errS < 1e-12);
        CHECK(countMask(1.0) > 0.0);
    }
    for (const double J : {1.0 / (1.01 * k), 1.01 * k}) {
        INFO("det F " << J);
        mapWithVolumeChange(J);
        // No cell keeps F, none is extended from one, and every particle is
        // left unstressed (F = I) rather than given a wrong stress.
        CHECK(countMask(1.0) == 0.0);
        CHECK(countMask(2.0) == 0.0);
        CHECK(sim.solid()->unsupportedParticles() == sim.state().particles.globalCount(comm));
        const auto [errF, errS] = affineErrors(sim, Eigen::Matrix3d::Identity(), 0.1, comm);
        CHECK(errF == 0.0);
        CHECK(errS == 0.0);
    }
}

TEST_CASE("A uniform particle stress reaches the faces inside the body, nothing outside",
          "[solid][mpi]") {
    // Both transfers (solid_model.stress_transfer): the normalised deposit
    // reproduces a uniform stress where the cells are full of solid.
    const Comm comm;
    for (StressTransfer transfer : {StressTransfer::Cells, StressTransfer::Faces}) {
        Simulation sim(discWithTransfer(transfer), comm);
        Eigen::Matrix2d A;
        A << 1.1, 0.3, -0.05, 0.95;
        setAffineReferenceMap(sim, A);
        const Eigen::Matrix2d sigma = 0.1 * (A * A.transpose() - Eigen::Matrix2d::Identity());
        const FaceStressCheck r = faceStressAgainst(sim, sigma, comm);
        INFO("transfer " << (transfer == StressTransfer::Cells ? "cells" : "faces"));
        CHECK(r.fullFaces > 1000.0); // the disc covers ~800 cells, two face families
        CHECK(r.fullError < 1e-12);
        CHECK(r.emptyValue == 0.0);
    }
}

TEST_CASE("A stress-free disc at rest stays at rest", "[solid][mpi]") {
    const Comm comm;
    CaseConfig c = discCase(0.0, 8);
    c.time.mode = TimeStepMode::Fixed;
    c.time.dt = 0.002;
    c.time.maxSteps = 100;
    Simulation sim(c, comm);
    while (!sim.finished()) {
        sim.step();
    }
    double maxSpeed = 0.0;
    for (int comp = 0; comp < 2; ++comp) {
        for (double v : test::gatherCells(sim, sim.state().velocity, comp, comm)) {
            maxSpeed = std::max(maxSpeed, std::abs(v));
        }
    }
    CHECK(maxSpeed <= 1e-10);
    CHECK(sim.solid()->diagnostics().maxStress < 1e-12);
}

TEST_CASE("Disc in the lid cavity: 40 steps do not depend on the rank count", "[solid][mpi]") {
    CaseConfig c = discCase(1.0, 8);
    c.time.maxSteps = 40;
    struct Result {
        std::vector<double> u, phi;
        Vec3 centroid;
    };
    const auto [parallel, serial] = test::parallelAndSerial(Comm(), [&](const Comm& comm) {
        Simulation sim(c, comm);
        while (!sim.finished()) {
            sim.step();
        }
        return Result{test::gatherCells(sim, sim.state().velocity, 0, comm),
                      test::gatherCells(sim, sim.state().volumeFraction, 0, comm),
                      sim.solid()->diagnostics().bodies[0].centroid};
    });
    const double du = test::maxAbsDifference(parallel.u, serial.u);
    const double scale = test::maxAbs(serial.u);
    const double dphi = test::maxAbsDifference(parallel.phi, serial.phi);
    const double dc = (serial.centroid - parallel.centroid).norm();
    INFO("max |du| " << du << " (scale " << scale << "), max |dphi| " << dphi << ", centroid "
                     << dc);
    // Bit for bit (measured 0 at 2-4 ranks).
    CHECK(scale > 0.0);
    CHECK(du == 0.0);
    CHECK(dphi == 0.0);
    CHECK(dc == 0.0);
}

TEST_CASE("Two bodies in contact do not mix their reference maps", "[solid][mpi]") {
    // Two blocks side by side; the right one is then translated rigidly by a
    // third of a cell away from the left one, so cells near the gap hold
    // particles of both bodies with reference maps that differ by that shift.
    // Each body is stress-free (F = I to round-off) only if a cell takes one
    // body's reference map and differences do not straddle the bodies; the
    // average over all particles gives det F far from 1 there.
    const Comm comm;
    auto block = [](const std::string& name, const std::string& lo, const std::string& hi) {
        return "{name: " + name + ", shape: {type: rectangle, lo: " + lo + ", hi: " + hi +
               "}, material: {density: 1, shear_modulus: 0.1, viscosity: 0.01}, "
               "particles_per_cell: 2}";
    };
    Simulation sim(discCase(0.0, 8,
                            {"solids=[" + block("left", "[0.2, 0.3]", "[0.5, 0.7]") + ", " +
                             block("right", "[0.5, 0.3]", "[0.8, 0.7]") + "]"}),
                   comm);
    const double shift = sim.state().grid().dx() / 3.0;
    test::forEachParticle(sim.state().particles, [&](ParticleSet& set, std::size_t p) {
        if (set.bodies()[p] == 1) {
            set.x(0)[p] += shift; // X stays: a rigid translation
        }
    });
    sim.solid()->update();
    const auto [errF, errS] = affineErrors(sim, Eigen::Matrix3d::Identity(), 0.1, comm);
    CHECK(errF < 1e-12);
    CHECK(errS < 1e-12);
}

TEST_CASE("F is exact for an affine map of a sphere in 3D", "[solid][mpi]") {
    const Comm comm;
    // cases/soft_sphere_cube.yaml on 16^3 cells, the lid at rest, a larger
    // sphere off the centre lines.
    const CaseConfig c =
        test::loadCaseFile("soft_sphere_cube.yaml",
                           {"mesh.cubes=[2,2,2]", "boundary.z_hi.velocity=[0,0,0]", "time.end=1",
                            "solids.0.shape.center=[0.45,0.5,0.55]", "solids.0.shape.radius=0.3"});
    Simulation sim(c, comm);
    // A rotation about (1, 2, 2)/3 by 0.6 times a volume-preserving stretch.
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(0.6, Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0).toRotationMatrix();
    const Eigen::Matrix3d A = R * Eigen::Vector3d(1.1, 1.0 / 1.1, 1.0).asDiagonal();
    const Eigen::Matrix3d inv = A.inverse();
    const Eigen::Vector3d centre(0.45, 0.5, 0.55);
    test::forEachParticle(sim.state().particles, [&](ParticleSet& set, std::size_t p) {
        const Eigen::Vector3d X =
            inv * (Eigen::Vector3d(set.x(0)[p], set.x(1)[p], set.x(2)[p]) - centre) + centre;
        for (int a = 0; a < 3; ++a) {
            set.refMap(a)[p] = X[a];
        }
    });
    sim.solid()->update();
    const auto [errF, errS] = affineErrors(sim, A, 0.1, comm);
    CHECK(errF < 1e-12);
    CHECK(errS < 1e-12);
    CHECK(sim.solid()->unsupportedParticles() == 0);
}

TEST_CASE("The cell transfer of the stress does not force the odd-even velocity mode",
          "[solid][mpi]") {
    // Its force is the central divergence of the cell stress: projected on
    // (-1)^(i+j) it vanishes (the sum telescopes), as F's central differences
    // do not see that mode either. The face transfer forces it.
    const Comm comm;
    for (StressTransfer transfer : {StressTransfer::Cells, StressTransfer::Faces}) {
        Simulation sim(discWithTransfer(transfer), comm);
        test::forEachParticle(sim.state().particles, [](ParticleSet& set, std::size_t p) {
            const double x = set.x(0)[p], y = set.x(1)[p];
            set.refMap(0)[p] = x + 0.02 * std::sin(7.0 * x) * std::cos(5.0 * y);
            set.refMap(1)[p] = y - 0.03 * std::cos(6.0 * x + 1.0) * std::sin(4.0 * y);
        });
        sim.solid()->update();
        INFO("transfer " << (transfer == StressTransfer::Cells ? "cells" : "faces"));
        for (int m = 0; m < 2; ++m) {
            const auto [projection, magnitude] = oddEvenForce(sim, m, comm);
            INFO("component " << m << ": projection " << projection << " of " << magnitude);
            CHECK(magnitude > 1e-3);
            if (transfer == StressTransfer::Cells) {
                CHECK(std::abs(projection) < 1e-12 * magnitude);
            } else {
                CHECK(std::abs(projection) > 1e-3 * magnitude);
            }
        }
    }
}
