// ExactSolutions: closed-form incompressible flows used as initial data,
// Dirichlet boundary data and references (docs/verification.md F1, F2). Pure
// functions of (x, t); nu is the kinematic viscosity.
#pragma once

#include "core/base/Types.hpp"
#include "core/state/CaseParameters.hpp"

#include <cmath>

namespace cubefsi {

// F1: u = -A cos(kx) sin(ky) e^{-2 nu k^2 t}, v = A sin(kx) cos(ky) e^{-2 nu k^2 t},
// p = -(A^2/4) (cos 2kx + cos 2ky) e^{-4 nu k^2 t}   (rho = 1 scaling of p).
struct TaylorGreenVortex {
    double A = 1.0;
    double k = 1.0;
    double nu = 0.0;
    Vec3 velocity(const Vec3& x, double t) const {
        const double e = std::exp(-2.0 * nu * k * k * t);
        return Vec3(-A * std::cos(k * x[0]) * std::sin(k * x[1]) * e,
                    A * std::sin(k * x[0]) * std::cos(k * x[1]) * e, 0.0);
    }
    double pressure(const Vec3& x, double t) const {
        const double e = std::exp(-4.0 * nu * k * k * t);
        return -0.25 * A * A * (std::cos(2.0 * k * x[0]) + std::cos(2.0 * k * x[1])) * e;
    }
};

// F2: the Ethier-Steinman (1994) Beltrami flow.
struct EthierSteinmanFlow {
    double a = M_PI / 4.0;
    double d = M_PI / 2.0;
    double nu = 0.0;
    Vec3 velocity(const Vec3& x, double t) const {
        const double e = std::exp(-nu * d * d * t);
        const double X = x[0], Y = x[1], Z = x[2];
        return Vec3(-a *
                        (std::exp(a * X) * std::sin(a * Y + d * Z) +
                         std::exp(a * Z) * std::cos(a * X + d * Y)) *
                        e,
                    -a *
                        (std::exp(a * Y) * std::sin(a * Z + d * X) +
                         std::exp(a * X) * std::cos(a * Y + d * Z)) *
                        e,
                    -a *
                        (std::exp(a * Z) * std::sin(a * X + d * Y) +
                         std::exp(a * Y) * std::cos(a * Z + d * X)) *
                        e);
    }
    double pressure(const Vec3& x, double t) const {
        const double e = std::exp(-2.0 * nu * d * d * t);
        const double X = x[0], Y = x[1], Z = x[2];
        return -0.5 * a * a *
               (std::exp(2 * a * X) + std::exp(2 * a * Y) + std::exp(2 * a * Z) +
                2 * std::sin(a * X + d * Y) * std::cos(a * Z + d * X) * std::exp(a * (Y + Z)) +
                2 * std::sin(a * Y + d * Z) * std::cos(a * X + d * Y) * std::exp(a * (Z + X)) +
                2 * std::sin(a * Z + d * X) * std::cos(a * Y + d * Z) * std::exp(a * (X + Y))) *
               e;
    }
};

// The exact velocity of a case's `initial` section (zero for a fluid at rest).
inline Vec3 exactVelocity(const CaseConfig& c, const Vec3& x, double t) {
    const double nu = c.fluid.viscosity / c.fluid.density;
    switch (c.initial.velocity) {
    case InitialVelocity::TaylorGreen:
        return TaylorGreenVortex{c.initial.amplitude, c.initial.wavenumber, nu}.velocity(x, t);
    case InitialVelocity::EthierSteinman:
        return EthierSteinmanFlow{c.initial.amplitude, c.initial.wavenumber, nu}.velocity(x, t);
    case InitialVelocity::Rest:
        break;
    }
    return Vec3::Zero();
}

} // namespace cubefsi
