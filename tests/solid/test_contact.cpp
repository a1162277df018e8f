// Contact (key contact) and the gaps of the per-body monitors: two discs
// closer than the contact range push each other with opposite forces, and
// the force they put on the mesh sums to zero to round-off (momentum is
// conserved); the gaps are the surface distances (to a wall, to the other
// body); forces and gaps are the same bits at every rank count; a disc
// pressed onto the floor is pushed up, and none acts beyond the range; a
// marker left behind by its body neither touches nor sets the gap; a heavy
// disc put down just above the floor stays at rest there (default damping,
// also with S5's reference-map settings); the outermost markers of a sphere
// stretched up to 2.5 times still touch. The wall tests run with the wall
// contact at the particles and on the cells (contact.walls); the wall force
// on the cells grows continuously as a disc is lowered onto the floor and,
// with several bodies, is each body's own.
#include "core/solid/CellWallContact.hpp"
#include "tests/support/CaseFiles.hpp"
#include "tests/support/CellFields.hpp"
#include "tests/support/SerialReference.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

using namespace cubefsi;

namespace {

std::string disc(const std::string& name, double x, double y, double r) {
    return "{name: " + name + ", shape: {type: circle, center: [" + test::exactText(x) + ", " +
           test::exactText(y) + "], radius: " + test::exactText(r) +
           "}, material: {density: 1, shear_modulus: 0.1, viscosity: 0.01}, "
           "particles_per_cell: 2}";
}

// The cavity (64^2 cells, lid at rest) with the given bodies and contact range (cells).
CaseConfig withBodies(const std::vector<std::string>& bodies, double range) {
    std::string list = "solids=[";
    for (std::size_t n = 0; n < bodies.size(); ++n) {
        list += (n ? ", " : "") + bodies[n];
    }
    return test::loadCaseFile("soft_disc_cavity.yaml", {"mesh.cells_per_cube=16", "time.end=1",
                                                        "boundary.y_hi.velocity=[0,0]", list + "]",
                                                        "contact.range=" + test::exactText(range)});
}

// Sum over the cells of the body force times the cell volume, per component.
Vec3 meshForce(const Simulation& sim, const Comm& comm) {
    Vec3 total = Vec3::Zero();
    const double cell = std::pow(sim.state().grid().dx(), 2);
    for (int a = 0; a < 2; ++a) {
        for (double f : test::gatherCells(sim, sim.state().bodyForce, a, comm)) {
            total[a] += f * cell;
        }
    }
    return total;
}

} // namespace

TEST_CASE("Two discs in contact push each other apart; the mesh force sums to zero",
          "[solid][mpi]") {
    const Comm comm;
    const double h = 1.0 / 64.0, r = 0.15;
    // Surfaces half a cell apart, the range 1.5 cells.
    const double gapWanted = 0.5 * h;
    const CaseConfig c = withBodies({disc("left", 0.5 - r - 0.5 * gapWanted, 0.5, r),
                                     disc("right", 0.5 + r + 0.5 * gapWanted, 0.5, r)},
                                    1.5);
    Simulation sim(c, comm);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    const Vec3 left = d.bodies[0].contactForce, right = d.bodies[1].contactForce;
    INFO("forces " << left.transpose() << " / " << right.transpose() << ", gaps "
                   << d.bodies[0].bodyGap << ", " << d.bodies[1].bodyGap);
    CHECK(left[0] < 0.0);        // pushed to the left
    CHECK(right[0] == -left[0]); // exactly opposite
    CHECK(right[1] == -left[1]);
    CHECK(std::abs(left[1]) < 1e-12 * std::abs(left[0])); // symmetric about y = 0.5
    // The outermost particles lie 0 to s = h/2 inside the surface, so the
    // particles' gap is the set-up's to within s.
    CHECK(d.bodies[0].bodyGap == d.bodies[1].bodyGap);
    CHECK(std::abs(d.bodies[0].bodyGap - gapWanted) <= 0.5 * h + 1e-12);
    const Vec3 total = meshForce(sim, comm);
    INFO("mesh force " << total.transpose());
    CHECK(total.norm() < 1e-12 * std::abs(left[0]));
    // The wall gaps: left disc's lowest surface at y = 0.35, leftmost at x = 0.5 - 2r - gap/2.
    CHECK(d.bodies[0].wallGap == Approx(0.5 - 2 * r - 0.5 * gapWanted).margin(0.5 * h));
}

TEST_CASE("No contact force beyond the range; a disc pressed on the floor is pushed up",
          "[solid][mpi]") {
    const Comm comm;
    const double h = 1.0 / 64.0;
    const std::string walls = GENERATE(std::string("particles"), std::string("cells"));
    INFO("contact.walls: " << walls);
    {
        Simulation sim(withBodies({disc("a", 0.3, 0.5, 0.1), disc("b", 0.6, 0.5, 0.1)}, 1.0), comm);
        const SolidDiagnostics d = sim.solid()->diagnostics();
        CHECK(d.bodies[0].contactForce.norm() == 0.0);
        CHECK(d.bodies[1].contactForce.norm() == 0.0);
        CHECK(std::isinf(d.bodies[0].bodyGap)); // 0.1 apart: beyond the search reach (2 + range) h
        CHECK(meshForce(sim, comm).norm() == 0.0);
    }
    {
        CaseConfig c = withBodies({disc("a", 0.5, 0.1 + 0.3 * h, 0.1)}, 1.0);
        c.contact.walls = walls == "cells" ? WallContact::Cells : WallContact::Particles;
        Simulation sim(c, comm);
        const SolidDiagnostics d = sim.solid()->diagnostics();
        INFO("force " << d.bodies[0].contactForce.transpose() << ", wall gap "
                      << d.bodies[0].wallGap);
        CHECK(d.bodies[0].contactForce[1] > 0.0);
        CHECK(std::abs(d.bodies[0].contactForce[0]) < 1e-12 * d.bodies[0].contactForce[1]);
        CHECK(d.bodies[0].wallGap < h);
        // All of it reaches the mesh (the wall takes the reaction).
        CHECK(meshForce(sim, comm)[1] == Approx(d.bodies[0].contactForce[1]).epsilon(1e-12));
        // With the shape of the body's excess weight: f = F phi / V_b in every
        // cell, so that rho g + f is a hydrostatic load where F carries the weight.
        const std::vector<double> f = test::gatherCells(sim, sim.state().bodyForce, 1, comm);
        const std::vector<double> phi = test::gatherCells(sim, sim.state().volumeFraction, 0, comm);
        const double perVolume = d.bodies[0].contactForce[1] / d.bodies[0].particleVolume;
        double worst = 0.0;
        long long cells = 0;
        for (std::size_t n = 0; n < f.size(); ++n) {
            worst = std::max(worst, std::abs(f[n] - perVolume * phi[n]));
            cells += phi[n] > 0.0 ? 1 : 0;
        }
        INFO("max |f - F phi / V| " << worst << " over " << cells << " cells with solid, F / V "
                                    << perVolume);
        CHECK(cells > 100);
        CHECK(worst <= 1e-12 * perVolume);
    }
}

TEST_CASE("Bodies touch across a periodic face as they do inside the domain", "[solid][mpi]") {
    const Comm comm;
    const double h = 1.0 / 64.0, r = 0.1, gap = 0.5 * h;
    // Two discs half a cell apart across x = 0 = 1 of a domain periodic in
    // x, and the same pair shifted by half the domain (32 cells) inside it.
    auto pair = [&](double shift) {
        CaseConfig c =
            withBodies({disc("left", std::fmod(1.0 - r - 0.5 * gap + shift, 1.0), 0.5, r),
                        disc("right", std::fmod(r + 0.5 * gap + shift, 1.0), 0.5, r)},
                       1.5);
        c.boundary.faces[0].type = FaceType::Periodic;
        c.boundary.faces[1].type = FaceType::Periodic;
        Simulation sim(c, comm);
        return sim.solid()->diagnostics().bodies;
    };
    const std::vector<SolidBodyDiagnostics> seam = pair(0.0), inside = pair(0.5);
    INFO("across the seam " << seam[0].contactForce.transpose() << ", inside "
                            << inside[0].contactForce.transpose());
    CHECK(seam[0].contactForce[0] <
          0.0); // the disc left of the gap is pushed left, through the seam
    CHECK(seam[1].contactForce[0] == -seam[0].contactForce[0]);
    CHECK(seam[0].contactForce[0] == Approx(inside[0].contactForce[0]).epsilon(1e-12));
    CHECK(seam[0].bodyGap == Approx(inside[0].bodyGap).epsilon(1e-12));
}

TEST_CASE("A marker left behind by its body neither touches nor sets the gap", "[solid][mpi]") {
    const Comm comm;
    const double h = 1.0 / 64.0;
    const std::string walls = GENERATE(std::string("particles"), std::string("cells"));
    INFO("contact.walls: " << walls);
    CaseConfig c = withBodies({disc("a", 0.5, 0.5, 0.1)}, 1.0);
    c.contact.walls = walls == "cells" ? WallContact::Cells : WallContact::Particles;
    Simulation sim(c, comm);
    const SolidDiagnostics before = sim.solid()->diagnostics();
    // One marker from inside the disc (so that the disc's own gap stays),
    // carried off to a quarter cell above the floor (as the flow at an
    // interface can strand one): alone in fluid cells.
    ParticleContainer& particles = sim.state().particles;
    double chosen = 1e300;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (std::hypot(set.x(0)[p] - 0.5, set.x(1)[p] - 0.5) < 0.03) {
                chosen = std::min(chosen, static_cast<double>(set.ids()[p]));
            }
        }
    }
    chosen = comm.min(chosen);
    long long moved = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (static_cast<double>(set.ids()[p]) == chosen) {
                set.x(0)[p] = 0.5;
                set.x(1)[p] = 0.25 * h;
                ++moved;
            }
        }
    }
    REQUIRE(comm.sum(moved) == 1);
    sim.solid()->migrateParticles();
    sim.solid()->update();
    const SolidDiagnostics after = sim.solid()->diagnostics();
    INFO("wall gap " << before.bodies[0].wallGap << " -> " << after.bodies[0].wallGap << ", force "
                     << after.bodies[0].contactForce.transpose());
    // The stranded marker is 0.25 h - s/2 = 0 from the floor, inside the range:
    // counted, it would push the whole disc up from there.
    CHECK(after.bodies[0].contactForce.norm() == 0.0);
    CHECK(after.bodies[0].wallGap == before.bodies[0].wallGap);
    CHECK(after.bodies[0].wallGap > 0.3);
}

TEST_CASE("Contact forces, gaps and the run with them do not depend on the rank count",
          "[solid][mpi]") {
    const double h = 1.0 / 64.0, r = 0.12;
    // Surfaces about 0.7 h apart, off centre: the contact has a tangential
    // part. With the wall contact on the cells, both discs also touch the
    // floor (each cell's share of the two bodies from their groups).
    const std::string walls = GENERATE(std::string("particles"), std::string("cells"));
    INFO("contact.walls: " << walls);
    const bool cells = walls == "cells";
    const double yLeft = cells ? r + 0.4 * h : 0.48, yRight = cells ? r + 0.6 * h : 0.52;
    CaseConfig c = withBodies(
        {disc("left", 0.5 - r - 0.25 * h, yLeft, r), disc("right", 0.5 + r + 0.25 * h, yRight, r)},
        1.5);
    c.contact.walls = cells ? WallContact::Cells : WallContact::Particles;
    c.time.maxSteps = 20;
    struct Result {
        std::vector<double> u, force;
        std::vector<SolidBodyDiagnostics> bodies;
    };
    const auto [parallel, serial] = test::parallelAndSerial(Comm(), [&](const Comm& comm) {
        Simulation sim(c, comm);
        while (!sim.finished()) {
            sim.step();
        }
        return Result{test::gatherCells(sim, sim.state().velocity, 0, comm),
                      test::gatherCells(sim, sim.state().bodyForce, 1, comm),
                      sim.solid()->diagnostics().bodies};
    });
    CHECK(test::maxAbs(serial.u) > 0.0);
    CHECK(test::maxAbs(serial.force) > 0.0);
    CHECK(test::maxAbsDifference(parallel.u, serial.u) == 0.0);
    CHECK(test::maxAbsDifference(parallel.force, serial.force) == 0.0);
    if (cells) { // both pushed up by the floor, and apart
        CHECK(serial.bodies[0].contactForce[1] > 0.0);
        CHECK(serial.bodies[1].contactForce[1] > 0.0);
        CHECK(serial.bodies[0].contactForce[0] < 0.0);
    }
    for (std::size_t b = 0; b < 2; ++b) {
        CHECK(parallel.bodies[b].contactForce == serial.bodies[b].contactForce);
        CHECK(parallel.bodies[b].bodyGap == serial.bodies[b].bodyGap);
        CHECK(parallel.bodies[b].wallGap == serial.bodies[b].wallGap);
        CHECK(parallel.bodies[b].centroid == serial.bodies[b].centroid);
    }
}

TEST_CASE("A heavy disc put down just above the floor stays at rest there with contact",
          "[solid][mpi]") {
    // cases/heavy_disc_settling.yaml at 32 x 64 with the default damping (its
    // case file sets 0.5), the disc's surface 0.015 above the floor, inside
    // the contact range of one cell (h = 1/32), at rest.
    // Also with the settings S5 needs with the reference map (the wall
    // contact on the cells, solid-weighted particle velocities, F left to
    // the extension at the body's edge; docs/verification.md).
    const Comm comm;
    const bool s5 = GENERATE(false, true);
    INFO((s5 ? "S5's reference-map settings" : "default settings"));
    std::vector<std::string> sets = {"mesh.cells_per_cube=16", "solids.0.shape.center=[0.5, 0.14]",
                                     "solid_model.artificial_viscosity=0.1", "contact.range=1",
                                     "time.end=4"};
    if (s5) {
        sets.insert(sets.end(), {"contact.walls=cells", "solid_model.particle_velocity=solid_face",
                                 "solid_model.edge_differences=extend"});
    }
    CaseConfig c = test::loadCaseFile("heavy_disc_settling.yaml", sets);
    Simulation sim(c, comm);
    double fastest = 0.0, lowestGap = 1.0;
    while (!sim.finished()) {
        sim.step();
        if (sim.state().time >= 2.0) {
            const SolidBodyDiagnostics d = sim.solid()->diagnostics().bodies[0];
            fastest = std::max(fastest, d.meanVelocity.norm());
            lowestGap = std::min(lowestGap, d.wallGap);
        }
    }
    if (comm.isRoot()) {
        std::cout << "resting disc" << (s5 ? " (S5's reference-map settings)" : "")
                  << ": largest mean speed over 2 <= t <= 4 " << fastest
                  << ", smallest gap to the floor " << lowestGap << "\n";
    }
    // Measured 1.5e-4 and 0.024 (0.77 h): the contact carries the disc's
    // weight. Without contact the disc also rests here, but sinks to 0.42 h.
    CHECK(fastest < 5e-4);
    CHECK(lowestGap > 0.6 / 32.0);
}

TEST_CASE("The wall contact on the cells grows continuously as a disc is lowered onto the floor",
          "[solid][mpi]") {
    // A disc lowered rigidly in steps of h / 32, from a surface 1.5 h above
    // the floor down to the floor (a body may not be seeded through a wall):
    // the force (contact.walls: cells) starts
    // at zero and grows monotonically and without a jump.
    const Comm comm;
    const double h = 1.0 / 64.0, r = 0.1;
    CaseConfig c = withBodies({disc("a", 0.5, r + 1.5 * h, r)}, 1.0);
    c.contact.walls = WallContact::Cells;
    Simulation sim(c, comm);
    std::vector<double> force;
    for (int n = 0; n <= 48; ++n) {
        if (n > 0) {
            ParticleContainer& particles = sim.state().particles;
            for (int l = 0; l < particles.numSets(); ++l) {
                for (Real& y : particles.set(l).x(1)) {
                    y -= h / 32.0;
                }
            }
            sim.solid()->migrateParticles();
            sim.solid()->update();
        }
        const SolidDiagnostics d = sim.solid()->diagnostics();
        CHECK(std::abs(d.bodies[0].contactForce[0]) <=
              1e-12 * std::abs(d.bodies[0].contactForce[1]) + 1e-300);
        force.push_back(d.bodies[0].contactForce[1]);
    }
    const double largest = *std::max_element(force.begin(), force.end());
    // jump: the largest change of the step from one step to the next (a
    // cell switching on at full push would be 17 % of the largest force
    // here, a particle at the particles' stiffness 8.5 %).
    double jump = 0.0, drop = 0.0;
    for (std::size_t n = 1; n < force.size(); ++n) {
        drop = std::max(drop, force[n - 1] - force[n]);
        if (n > 1) {
            jump = std::max(jump, std::abs(force[n] - 2.0 * force[n - 1] + force[n - 2]));
        }
    }
    INFO("force from " << force.front() << " to " << force.back() << ", largest change of step "
                       << jump << ", largest drop " << drop);
    CHECK(force.front() == 0.0);
    CHECK(largest > 0.0);
    CHECK(drop <= 1e-12 * largest);
    CHECK(jump <= 0.03 * largest); // measured 0.9 %
    CHECK(CellWallContact::pushFraction(CellWallContact::kNoPushFraction) == 0.0);
    CHECK(CellWallContact::pushFraction(CellWallContact::kFullPushFraction) == 1.0);
    CHECK(CellWallContact::pushFraction(0.4) == Approx(0.5).epsilon(1e-14));
}

TEST_CASE("The wall contact on the cells of several bodies is each body's own", "[solid][mpi]") {
    // A disc on the floor, and far from every wall a touching pair (two
    // deposit groups; the pair's second disc alone in the second group,
    // which is skipped): the disc on the floor is pushed as when it is
    // alone, the pair not at all by the walls.
    const Comm comm;
    const double h = 1.0 / 64.0, r = 0.1;
    const std::string onFloor = disc("floor", 0.2, r + 0.3 * h, r);
    CaseConfig alone = withBodies({onFloor}, 1.0);
    alone.contact.walls = WallContact::Cells;
    CaseConfig three = withBodies(
        {onFloor, disc("b", 0.6, 0.5, r), disc("c", 0.6 + 2.0 * r + 0.5 * h, 0.5, r)}, 1.0);
    three.contact.walls = WallContact::Cells;
    const Vec3 single = Simulation(alone, comm).solid()->diagnostics().bodies[0].contactForce;
    const std::vector<SolidBodyDiagnostics> bodies =
        Simulation(three, comm).solid()->diagnostics().bodies;
    INFO("alone " << single.transpose() << ", with the pair " << bodies[0].contactForce.transpose()
                  << "; pair " << bodies[1].contactForce.transpose() << ", "
                  << bodies[2].contactForce.transpose());
    CHECK(single[1] > 0.0);
    CHECK(bodies[0].contactForce[1] == Approx(single[1]).epsilon(1e-14));
    CHECK(bodies[0].contactForce[0] == Approx(single[0]).margin(1e-14 * single[1]));
    CHECK(std::abs(bodies[1].contactForce[1]) <=
          1e-12 * std::abs(bodies[1].contactForce[0])); // along x only
    CHECK(bodies[1].contactForce[0] < 0.0);
    CHECK(bodies[2].contactForce[0] == -bodies[1].contactForce[0]);
}

TEST_CASE("A stretched sphere's outermost markers still touch", "[solid][mpi]") {
    // A sphere near the x_lo wall, stretched along x by lambda (and by
    // lambda^(-1/2) across, volume kept): the markers at its thin x-ends are
    // the sparsest and have the least solid fraction around them. The wall
    // gap is set by the outermost attached marker, so it equals the smallest
    // x of all markers minus s/2 exactly as long as those still count.
    const Comm comm;
    const double h = 1.0 / 32.0, r = 0.15, s = 0.5 * h;
    const double lambda = GENERATE(1.25, 1.5, 2.0, 2.5);
    const CaseConfig c = test::loadCaseFile(
        "soft_sphere_cube.yaml",
        {"boundary.z_hi.velocity=[0,0,0]", "contact.range=1.5",
         "solids.0.shape.center=[" + test::exactText(0.1 + lambda * r) + ", 0.5, 0.5]",
         "solids.0.shape.radius=" + test::exactText(r)});
    Simulation sim(c, comm);
    ParticleContainer& particles = sim.state().particles;
    const Vec3 centre(0.1 + lambda * r, 0.5, 0.5);
    const Vec3 stretch(lambda, 1.0 / std::sqrt(lambda), 1.0 / std::sqrt(lambda));
    double lowest = 1.0;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        for (int a = 0; a < 3; ++a) {
            for (Real& x : set.x(a)) {
                x = centre[a] + stretch[a] * (x - centre[a]);
            }
        }
        for (const Real x : set.x(0)) {
            lowest = std::min(lowest, x);
        }
    }
    sim.solid()->migrateParticles();
    sim.solid()->update();
    lowest = comm.min(lowest);
    const SolidDiagnostics d = sim.solid()->diagnostics();
    INFO("stretch " << lambda << ": wall gap " << d.bodies[0].wallGap << ", outermost marker at "
                    << lowest);
    CHECK(d.bodies[0].wallGap == lowest - 0.5 * s);
}
