// SolidToMesh: the solid's coupling to the mesh, the one writer of the
// solid stress on faces, the volume fraction phi, the mixture's density and
// viscosity and the contact body force after the start (docs/method.md).
//
// The stress. Default (solid_model.stress_transfer: cells): sigma_c = (sum w
// sigma_p / sum w) min(phi_c, 1) at the cells (tent weights, phi_c = sum w
// V_p / V) and each face the mean of its two cells, so the force, the
// compact divergence of the face values, is the central divergence of
// sigma_c: the adjoint of the central differences that give F, blind like
// them to the grid-scale (odd-even) velocity. Option `faces`: sigma_f = (sum
// w sigma_p / sum w) min(phi_f, 1) per face family; it forces the odd-even
// velocity, and the discrete system gains energy that way (docs/verification.md,
// S4). Both normalise inside the solid, so particle-density noise does not
// become force.
//
// The mixture: phi = sum_b phi_b (solid_model.volume_fraction_kernel), rho
// and mu the phi-weighted mixture with phi clipped at 1 (an over-full cell is
// solid), and the contact force F_b spread as (F_b / V_b) phi_b, the shape of
// the body's excess weight. Ghosts are valid after write(). All calls are
// collective.
#pragma once

#include "core/base/Comm.hpp"
#include "core/solid/Materials.hpp"
#include "core/solid/SolidWorkspace.hpp"
#include "core/state/CaseParameters.hpp"
#include "core/state/SimulationState.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/HaloExchanger.hpp"

#include <vector>

namespace cubefsi {

class SolidToMesh {
public:
    // halo: the state's halo plan; materials: the bodies' table (kept by reference).
    SolidToMesh(const SolidModelConfig& model, const FluidConfig& fluid, bool contact,
                SimulationState& state, HaloExchanger& halo, BoundaryFill& boundary,
                SolidWorkspace& work, const std::vector<Material>& materials);

    // The particles' stress to the faces, then phi, rho, mu and (contact on)
    // the body force from each body's contact force per unit volume (one
    // entry per body; not read with contact off).
    void write(const std::vector<Vec3>& contactPerVolume);
    // The initial velocity of the bodies (solids[].velocity, in body order)
    // in the cells they cover: u becomes the mixture's mass-averaged velocity
    // ((1 - phi) rho_f u + sum_b phi_b rho_b u_b) / rho, with phi clipped at
    // 1 as in rho. Interior cells only; after write().
    void imposeBodyVelocities(const std::vector<std::array<double, 3>>& bodyVelocity,
                              Field& velocity);

    // Per body, per local cube: sum min(phi_b, 1) V_cell of the last write().
    const std::vector<std::vector<double>>& bodyClippedVolume() const {
        return m_bodyClippedVolume;
    }

private:
    void faceStress();
    void cellStressToFaces();
    void volumeFractionAndMixture(const std::vector<Vec3>& contactPerVolume);

    StressTransfer m_stressTransfer;
    double m_fluidDensity, m_fluidViscosity;
    bool m_contact;
    SimulationState& m_state;
    HaloExchanger& m_halo;
    BoundaryFill& m_boundary;
    SolidWorkspace& m_work;
    const std::vector<Material>& m_materials;
    int m_dim;
    Field m_faceWeight; // face transfer: sum w V per face family
    Field m_faceValues; // face transfer: sum w V sigma per face family
    Field m_cellStress; // cell transfer: the unique stress components at cells
    std::vector<std::vector<double>> m_bodyClippedVolume;
};

} // namespace cubefsi
