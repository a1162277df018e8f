// SolidDiagnostics: what the monitors report of the solid, read from the
// state (particles, phi), the contact's last gaps and forces, and the
// clipped volumes of the last mesh update. Sums are exact, so the result is
// the same on every partition (bit for bit). Collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/BodyContact.hpp"
#include "core/solid/Contact.hpp"
#include "core/state/SimulationState.hpp"

#include <vector>

namespace cubefsi {

struct SolidBodyDiagnostics {
    Vec3 centroid = Vec3::Zero();     // volume-weighted mean of x - wrapShift
    Vec3 meanVelocity = Vec3::Zero(); // volume-weighted mean of vPrev
    double particleVolume = 0.0;      // sum V_p
    long long particles = 0;
    double clippedMeshVolume = 0.0;      // sum min(phi_body, 1) V_cell of the last update
    double detFMin = 0.0, detFMax = 0.0; // over the body's particles
    double maxStress = 0.0;              // max |sigma_p| (Frobenius) over them
    // Smallest surface gap to a wall and to another body (BodyContact;
    // infinity when none is within reach), and the contact force on it.
    double wallGap = BodyContact::kNone, bodyGap = BodyContact::kNone;
    Vec3 contactForce = Vec3::Zero();
};

struct SolidDiagnostics {
    std::vector<SolidBodyDiagnostics> bodies;
    double meshVolume = 0.0;        // sum phi V_cell (conserved by the weights)
    double clippedMeshVolume = 0.0; // sum min(phi, 1) V_cell (what is meaningful)
    double overfullFraction = 0.0;  // solid cells (phi > 0.5) with phi > 1.05, fraction
    double detFMin = 0.0, detFMax = 0.0;
    double detFP01 = 0.0, detFP99 = 0.0; // 1st and 99th percentiles over particles
    long long detFOutside = 0;           // particles with det F outside [0.5, 2]
    double maxStress = 0.0;              // max |sigma_p| (Frobenius)
    // det B - 1 = (det F)^2 - 1 (zero for an incompressible solid): 1st, 50th
    // and 99th percentiles over particles.
    double detBMinus1P01 = 0.0, detBMinus1P50 = 0.0, detBMinus1P99 = 0.0;
};

// The diagnostics of the state now; contact must be current for the
// particles, bodyClippedVolume is SolidToMesh::bodyClippedVolume().
SolidDiagnostics diagnoseSolid(const SimulationState& state, const Comm& comm,
                               const Contact& contact,
                               const std::vector<std::vector<double>>& bodyClippedVolume);

} // namespace cubefsi
