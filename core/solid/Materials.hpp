// Materials: the bodies' material table as the mixture and the solid stress
// use it, the elastic wave speed, the damped viscosity and the neo-Hookean
// stress. Header-only: the time-step control needs the wave speeds without
// the solid's classes.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "particles/ParticleSet.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace cubefsi {

// sqrt(G / rho_s): the speed of a solid's elastic (shear) waves.
inline double elasticWaveSpeed(const MaterialConfig& material) {
    return std::sqrt(material.shearModulus / material.density);
}

// A body's viscosity in the mixture: mu_s plus the artificial Kelvin-Voigt
// damping alpha rho_s c_s h (key solid_model.artificial_viscosity = alpha).
//
// Why the damping: the marker particles sample the mesh at offsets that
// change as the solid moves, so the transfers are not adjoint to each other
// and a purely elastic solid (mu_s = 0) has grid modes that grow from
// round-off (Eastwood 1987 describes the same anti-diffusion of shifted
// particle quadrature; docs/method.md has the measured rates). The damping
// removes them; it vanishes as O(h) and, relative to the elastic stress, is
// alpha (omega h / c_s) for a motion of frequency omega.
inline double dampedSolidViscosity(const MaterialConfig& material, double artificialViscosity,
                                   double h) {
    return material.viscosity +
           artificialViscosity * material.density * elasticWaveSpeed(material) * h;
}

// One body's material as the mixture uses it.
struct Material {
    double density;      // rho_s
    double shearModulus; // G
    double viscosity;    // the damped viscosity (dampedSolidViscosity)
    double waveSpeed() const { return std::sqrt(shearModulus / density); }
};

// The table of every body's material, in body order; h: the cell size.
inline std::vector<Material> makeMaterials(const std::vector<SolidConfig>& solids,
                                           double artificialViscosity, double h) {
    std::vector<Material> table;
    for (const SolidConfig& s : solids) {
        table.push_back(Material{s.material.density, s.material.shearModulus,
                                 dampedSolidViscosity(s.material, artificialViscosity, h)});
    }
    return table;
}

// The fastest elastic wave speed over the bodies (0: none).
inline double maxWaveSpeed(const std::vector<Material>& materials) {
    double c = 0.0;
    for (const Material& m : materials) {
        c = std::max(c, m.waveSpeed());
    }
    return c;
}

// The neo-Hookean stress sigma = G (B - I) of particle p into its stress
// work array (B = F F^T, symmetric).
inline void storeNeoHookeanStress(ParticleSet& set, std::size_t p, double G,
                                  const Eigen::Matrix3d& B) {
    set.sigma(SigmaXX)[p] = G * (B(0, 0) - 1.0);
    set.sigma(SigmaYY)[p] = G * (B(1, 1) - 1.0);
    set.sigma(SigmaZZ)[p] = G * (B(2, 2) - 1.0);
    set.sigma(SigmaXY)[p] = G * B(0, 1);
    set.sigma(SigmaYZ)[p] = G * B(1, 2);
    set.sigma(SigmaZX)[p] = G * B(2, 0);
}

} // namespace cubefsi
