// Pressure Poisson solvers: second-order accuracy against manufactured
// solutions with a density ratio of 1000 (Neumann walls, a periodic axis, an
// outflow face).
//
// Every expected value is independent of the rank count, and every REQUIRE
// tests a value that is identical on all ranks (global reductions), so a
// failure never leaves some ranks waiting in a collective.
#include "tests/support/PoissonProblems.hpp"

#include <catch2/catch.hpp>

using namespace cubefsi;
using namespace cubefsi::test;

// ===========================================================================
// Accuracy

TEST_CASE("Poisson: second order with density ratio 1000 in 2D (walls, periodic, outflow)",
          "[poisson][accuracy][mpi]") {
    for (AxisKind x : {AxisKind::Walls, AxisKind::Periodic, AxisKind::Outflow}) {
        requireSecondOrder(spec(2, 32, 8, x), {32, 64, 128}, PoissonSolverKind::MgCg);
    }
}

TEST_CASE("Poisson: second order with density ratio 1000 in 3D (walls, outflow)",
          "[poisson][accuracy][mpi]") {
    requireSecondOrder(spec(3, 32, 8), {32, 64}, PoissonSolverKind::MgCg);
    requireSecondOrder(spec(3, 16, 8, AxisKind::Outflow, AxisKind::Walls, AxisKind::Periodic),
                       {16, 32}, PoissonSolverKind::MgCg);
}
