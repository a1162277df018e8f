// Kinematics: how the solid's deformation is known at the particles, one
// implementation per solid_model.deformation:
//
//   ReferenceMapKinematics      the particles carry X; X to the cells,
//                               F^-1 = dX/dx there, F back at the particles
//   VelocityGradientKinematics  the particles carry B = F F^T and advance it
//                               with L = grad u (the earlier model)
//
// Either way particleStress() leaves F, B = F F^T and sigma_p = G (B - I) at
// every particle (ParticleSet::defGrad, leftCauchyGreen, sigma). A model adds
// its own stages to the step through stages(): each says where in the step
// it runs, so the step is built without asking which model it is.
// makeKinematics (KinematicsFactory) is the only code that knows them all.
#pragma once

#include "core/solid/Materials.hpp"
#include "core/solid/SolidWorkspace.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"

#include <functional>
#include <string>
#include <vector>

namespace cubefsi {

class DeformationGradient;

// Where a model's stage runs in the step (docs/method.md, the step).
enum class KinematicsPlace {
    AfterParticleVelocity, // with u^n and U_f^n, before the fluid step
    BeforeParticleMove,    // after the correction, the particles still at x^n
    AfterMigration,        // the particles at x^{n+1} on their cubes, before the stress
};

struct KinematicsStage {
    KinematicsPlace place;
    std::string id;    // stable, for timing.json and scripts
    std::string label; // for people
    std::function<void(double dt)> run;
};

class Kinematics {
public:
    virtual ~Kinematics() = default;

    // The model's stages, in step order within each place. The object must
    // outlive the returned functions.
    virtual std::vector<KinematicsStage> stages() = 0;
    // F, B = F F^T and sigma_p = G (B - I) at every particle, from the
    // particles' state after the AfterMigration stages (collective).
    virtual void particleStress(const std::vector<Material>& materials) = 0;
    // Particles that found no valid cell for F in the last particleStress()
    // (collective sum; 0 for a model whose particles carry their own B).
    virtual long long unsupportedParticles() const = 0;
    // F at the cells and its mask, for output; null when the model has none.
    virtual const DeformationGradient* cellDeformation() const = 0;
    // X at cell centres (local), for output; zero where the model has none.
    virtual void referenceMapAtCells(Field& out) const = 0;
};

} // namespace cubefsi
