// Case parameters for solid tests, built in code (no YAML).
#pragma once

#include "core/state/CaseParameters.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace cubefsi::test {

// The soft disc of docs/verification.md S2 (radius 0.2 at (0.6, 0.5), rho 1,
// G 0.1, mu 0.01) in the unit cavity with lid speed `lid`, cubes x cubes of
// n cells, CFL-controlled steps.
inline CaseConfig discInCavityCase(double lid, int cubes, int n) {
    CaseConfig c;
    c.domain.dimension = 2;
    c.domain.lo = {0.0, 0.0, 0.0};
    c.domain.hi = {1.0, 1.0, 1.0};
    c.mesh.cubes = {cubes, cubes, 1};
    c.mesh.cellsPerCube = n;
    c.fluid.viscosity = 0.01;
    c.boundary.faces[3].velocity = {lid, 0.0, 0.0};
    SolidConfig disc;
    disc.name = "disc";
    disc.shape.kind = ShapeKind::Circle;
    disc.shape.center = {0.6, 0.5, 0.0};
    disc.shape.radius = 0.2;
    disc.material = {1.0, 0.1, 0.01};
    disc.particlesPerCell = {2, 2, 1};
    c.solids.push_back(disc);
    c.time.end = 1.0;
    c.time.mode = TimeStepMode::Cfl;
    c.time.cfl = 0.5;
    return c;
}

// Study switches of the solid benchmarks (environment; CI never sets them):
// CUBEFSI_VF_KERNEL=tent (solid_model.volume_fraction_kernel) and
// CUBEFSI_STRESS_TRANSFER=faces or cells (solid_model.stress_transfer), to
// compare with the defaults. Any other value is an error, so a typo does not
// silently run the default.
inline CaseConfig withStudySwitches(CaseConfig c) {
    if (const char* kernel = std::getenv("CUBEFSI_VF_KERNEL")) {
        if (std::string(kernel) != "tent") {
            throw std::runtime_error("CUBEFSI_VF_KERNEL: '" + std::string(kernel) + "'; allowed: tent");
        }
        c.volumeFractionKernel = VolumeFractionKernel::Tent;
    }
    if (const char* stress = std::getenv("CUBEFSI_STRESS_TRANSFER")) {
        const std::string v(stress);
        if (v != "cells" && v != "faces") {
            throw std::runtime_error("CUBEFSI_STRESS_TRANSFER: '" + v + "'; allowed: cells, faces");
        }
        c.stressTransfer = v == "cells" ? StressTransfer::Cells : StressTransfer::Faces;
    }
    return c;
}

} // namespace cubefsi::test
