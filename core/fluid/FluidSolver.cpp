#include "core/fluid/FluidSolver.hpp"

#include "core/base/Ab2.hpp"
#include "core/base/Error.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace cubefsi {

namespace {

// Calls fn(cube, axis, i, j, k, inward) for every face on a domain boundary
// that prescribes the normal velocity (wall, slip, inflow); (i, j, k) indexes
// the face (low-face convention), inward is +1 or -1 along the axis.
template <class Fn>
void forEachPrescribedBoundaryFace(const SimulationState& state, const BoundaryFill& boundary,
                                   Fn&& fn) {
    const CubeLayout& L = state.layout();
    for (int face = 0; face < 2 * L.dim; ++face) {
        const FaceType type = boundary.face(face).type;
        if (type == FaceType::Periodic || type == FaceType::Outflow) {
            continue;
        }
        const int a = faceAxis(face);
        const int wallIndex = faceSide(face) == 0 ? 0 : L.n;
        const int inward = faceSide(face) == 0 ? 1 : -1;
        forEachOwnedCube(state.grid(), state.partition(), [&](const OwnedCube& cube) {
            if (!cube.isBoundaryFace(face)) {
                return;
            }
            int lo[3] = {0, 0, 0};
            int hi[3] = {L.n, L.n, L.nz()};
            lo[a] = wallIndex;
            hi[a] = wallIndex + 1;
            for (int k = lo[2]; k < hi[2]; ++k) {
                for (int j = lo[1]; j < hi[1]; ++j) {
                    for (int i = lo[0]; i < hi[0]; ++i) {
                        fn(cube.local, a, i, j, k, inward);
                    }
                }
            }
        });
    }
}

} // namespace

FluidSolver::FluidSolver(SimulationState& state, const Comm& comm, HaloExchanger& halo,
                         BoundaryFill& boundary, PoissonSolver& poisson, const Vec3& gravity,
                         ViscousSolver* viscous)
    : m_state(state), m_comm(comm), m_halo(halo), m_boundary(boundary), m_poisson(poisson),
      m_viscous(viscous), m_gravity(gravity),
      m_rhs("momentum_rhs", state.layout(), state.partition().numMyCubes(), state.dimension()),
      m_predicted("predicted_velocity", state.layout(), state.partition().numMyCubes(),
                  state.dimension()),
      m_poissonRhs("poisson_rhs", state.layout(), state.partition().numMyCubes(), 1),
      m_faceAccel("face_acceleration", state.layout(), state.partition().numMyCubes(),
                  state.dimension()),
      m_faceAccelNew("face_acceleration_new", state.layout(), state.partition().numMyCubes(),
                     state.dimension()),
      m_viscousWork("viscous_rhs", state.layout(), viscous ? state.partition().numMyCubes() : 0,
                    state.dimension()) {
    m_poisson.setDensity(m_state.density);
}

namespace {

// The fields one cube's momentum right-hand side reads and writes.
struct MomentumViews {
    ConstFieldView u[3], uf[3], sigma[3][3], rho, mu;
    FieldView r[3];
    FieldView compact[3]; // split form only
};

// What crosses the low face (along axis a) of cell (ri, rj, rk), between
// L = r - e_a and r: the mass flux and, per momentum component m, the viscous
// and solid stress minus the advected momentum (the face's flux G_m).
template <int D> struct FaceFlux {
    Real mass;
    Real g[D];
    Real compact[D]; // Split only: the compact viscous flux mu_f c (u_R - u_L) / h, not in g
};

// Split: the compact part of the viscous flux (the normal derivative across
// the face, twice for the normal component) goes to `compact` instead of g,
// for the implicit step; otherwise g holds the whole flux.
template <int D, bool Split>
inline FaceFlux<D> faceFlux(const MomentumViews& v, int a, int ri, int rj, int rk, Real invH) {
    const Axis e(a);
    const int li = ri - e.di;
    const int lj = rj - e.dj;
    const int lk = rk - e.dk;
    FaceFlux<D> f;
    f.mass = 0.5 * (v.rho(li, lj, lk) + v.rho(ri, rj, rk)) * v.uf[a](ri, rj, rk);
    const Real muF = 0.5 * (v.mu(li, lj, lk) + v.mu(ri, rj, rk));
    for (int m = 0; m < D; ++m) {
        const ConstFieldView& um = v.u[m];
        const Real uFace = 0.5 * (um(li, lj, lk) + um(ri, rj, rk));
        // Normal derivative compact across the face; the transposed
        // gradient's tangential part averaged from the two cells' central
        // differences.
        Real tau = (um(ri, rj, rk) - um(li, lj, lk)) * invH;
        if (m == a) {
            tau *= 2.0;
        }
        Real cross = 0.0;
        if (m != a) {
            const Axis t(m);
            const ConstFieldView& ua = v.u[a];
            const Real dRight =
                ua(ri + t.di, rj + t.dj, rk + t.dk) - ua(ri - t.di, rj - t.dj, rk - t.dk);
            const Real dLeft =
                ua(li + t.di, lj + t.dj, lk + t.dk) - ua(li - t.di, lj - t.dj, lk - t.dk);
            cross = 0.25 * (dRight + dLeft) * invH;
        }
        // Fluid and solid stresses act through the face.
        if constexpr (Split) {
            f.compact[m] = muF * tau;
            f.g[m] = muF * cross + v.sigma[a][m](ri, rj, rk) - f.mass * uFace;
        } else {
            if (m != a) {
                tau += cross;
            }
            f.g[m] = muF * tau + v.sigma[a][m](ri, rj, rk) - f.mass * uFace;
        }
    }
    return f;
}

// The momentum right-hand side of one cube (see momentumRhs), with the
// dimension a template parameter so that the loops over axes and components
// unroll. Each face's flux is computed once: in k, j, i order a cell's high
// face along x is carried to the next cell, along y kept in a row and along
// z in a plane until the cell above reads it as its low face. The sums run
// in the same order as face by face per cell (low, high; x, y, z).
template <int D, bool Split>
void momentumRhsCube(const MomentumViews& v, int n, Real invH, std::vector<FaceFlux<D>>& row,
                     std::vector<FaceFlux<D>>& plane) {
    const int nz = D == 3 ? n : 1;
    row.resize(static_cast<std::size_t>(n));
    plane.resize(static_cast<std::size_t>(D == 3 ? n * n : 0));
    for (int k = 0; k < nz; ++k) {
        for (int j = 0; j < n; ++j) {
            FaceFlux<D> xHigh = faceFlux<D, Split>(v, 0, 0, j, k, invH); // low face of cell 0
            for (int i = 0; i < n; ++i) {
                FaceFlux<D> faces[2 * D];
                faces[0] = xHigh;
                faces[1] = xHigh = faceFlux<D, Split>(v, 0, i + 1, j, k, invH);
                FaceFlux<D>& yKept = row[static_cast<std::size_t>(i)];
                faces[2] = j == 0 ? faceFlux<D, Split>(v, 1, i, j, k, invH) : yKept;
                faces[3] = yKept = faceFlux<D, Split>(v, 1, i, j + 1, k, invH);
                if constexpr (D == 3) {
                    FaceFlux<D>& zKept = plane[static_cast<std::size_t>(i + n * j)];
                    faces[4] = k == 0 ? faceFlux<D, Split>(v, 2, i, j, k, invH) : zKept;
                    faces[5] = zKept = faceFlux<D, Split>(v, 2, i, j, k + 1, invH);
                }
                Real acc[3] = {0.0, 0.0, 0.0};
                Real compact[3] = {0.0, 0.0, 0.0};
                Real massDiv = 0.0;
                for (int f = 0; f < 2 * D; ++f) {
                    const Real sign = f % 2 == 0 ? -1.0 : 1.0;
                    massDiv += sign * faces[f].mass;
                    for (int m = 0; m < D; ++m) {
                        acc[m] += sign * faces[f].g[m];
                        if constexpr (Split) {
                            compact[m] += sign * faces[f].compact[m];
                        }
                    }
                }
                // Subtracting u_c div(rho U) turns the conservative flux
                // difference into rho u.grad u: the predictor divides by
                // rho^n, which is only consistent with the advective form.
                for (int m = 0; m < D; ++m) {
                    v.r[m](i, j, k) = invH * (acc[m] + v.u[m](i, j, k) * massDiv);
                    if constexpr (Split) {
                        v.compact[m](i, j, k) = invH * compact[m];
                    }
                }
            }
        }
    }
}

} // namespace

void FluidSolver::momentumRhs(Field& out) const {
    momentumRhs(out, nullptr);
}

void FluidSolver::momentumRhs(Field& out, Field* compact) const {
    const CubeLayout& L = m_state.layout();
    const int dim = L.dim;
    const Real invH = 1.0 / m_state.grid().dx();
    // The kept faces (one allocation per call, reused by every cube).
    std::vector<FaceFlux<2>> row2, plane2;
    std::vector<FaceFlux<3>> row3, plane3;
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        MomentumViews v;
        for (int a = 0; a < dim; ++a) {
            v.u[a] = m_state.velocity.view(cube.local, a);
            v.uf[a] = m_state.faceVelocity.view(cube.local, a);
            v.r[a] = out.view(cube.local, a);
            if (compact) {
                v.compact[a] = compact->view(cube.local, a);
            }
            for (int m = 0; m < dim; ++m) {
                v.sigma[a][m] = m_state.solidStress.view(cube.local, a * dim + m);
            }
        }
        v.rho = m_state.density.view(cube.local);
        v.mu = m_state.viscosity.view(cube.local);
        if (dim == 3) {
            compact ? momentumRhsCube<3, true>(v, L.n, invH, row3, plane3)
                    : momentumRhsCube<3, false>(v, L.n, invH, row3, plane3);
        } else {
            compact ? momentumRhsCube<2, true>(v, L.n, invH, row2, plane2)
                    : momentumRhsCube<2, false>(v, L.n, invH, row2, plane2);
        }
    });
}

void FluidSolver::predictCells(double dt, ViscousStats& viscous) {
    const bool implicit = m_viscous != nullptr;
    if (implicit) {
        momentumRhs(m_rhs, &m_viscousWork); // m_viscousWork: D u^n, the compact viscous part
    } else {
        momentumRhs(m_rhs);
    }
    const Ab2Weights ab2 = ab2Weights(dt, m_state.hasRhsHistory ? m_state.dtPrev : 0.0);
    const Real b0 = ab2.current;
    const Real b1 = ab2.previous;
    const Real explicitViscous = implicit ? 1.0 - m_viscous->theta() : 0.0;
    // The guess takes the viscous change at t^n (forward Euler) unless the
    // operator is stiff, where forward Euler would amplify the grid modes.
    Real guessViscous = 0.0;
    if (implicit) {
        const ScopedTimer timed(m_viscousTimer);
        m_viscous->setCoefficients(m_state.density, m_state.viscosity, dt, m_mixtureChanged);
        m_mixtureChanged = false;
        guessViscous = m_viscous->stiff() ? 0.0 : 1.0;
    }
    const CubeLayout& L = m_state.layout();
    faceAccelerations(m_state.pressure, m_gravity, m_faceAccel); // a_f(p^n)
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView rho = m_state.density.view(cube.local);
        for (int m = 0; m < L.dim; ++m) {
            const Axis e(m);
            const ConstFieldView u = m_state.velocity.view(cube.local, m);
            const ConstFieldView r = m_rhs.view(cube.local, m);
            const ConstFieldView rPrev = m_state.momentumRhsPrev.view(cube.local, m);
            const ConstFieldView af = m_faceAccel.cview(cube.local, m);
            const FieldView us = m_predicted.view(cube.local, m);
            if (!implicit) {
                forEachCell(L, [&](int i, int j, int k) {
                    const Real cellAccel = 0.5 * (af(i, j, k) + af(i + e.di, j + e.dj, k + e.dk));
                    us(i, j, k) = u(i, j, k) +
                                  dt / rho(i, j, k) * (b0 * r(i, j, k) - b1 * rPrev(i, j, k)) +
                                  dt * cellAccel;
                });
                continue;
            }
            // Crank-Nicolson: (rho/dt) u* - theta D u* = (rho/dt) u^n + AB2(R) + (1 - theta) D u^n
            // + rho a_c(p^n), overwriting D u^n with that right-hand side.
            const FieldView rhs = m_viscousWork.view(cube.local, m);
            forEachCell(L, [&](int i, int j, int k) {
                const Real cellAccel = 0.5 * (af(i, j, k) + af(i + e.di, j + e.dj, k + e.dk));
                const Real advance =
                    b0 * r(i, j, k) - b1 * rPrev(i, j, k) + rho(i, j, k) * cellAccel;
                us(i, j, k) =
                    u(i, j, k) + dt / rho(i, j, k) * (advance + guessViscous * rhs(i, j, k));
                rhs(i, j, k) =
                    rho(i, j, k) / dt * u(i, j, k) + advance + explicitViscous * rhs(i, j, k);
            });
        }
    });
    std::swap(m_rhs.data(), m_state.momentumRhsPrev.data());
    m_state.dtPrev = dt;
    m_state.hasRhsHistory = true;
    m_halo.exchange(m_predicted);
    m_boundary.fillVector(m_predicted);
    if (implicit) {
        // The guess's ghosts carry the boundary values of t^{n+1}: the solve
        // keeps them (Dirichlet walls, inflow, profiles) and corrects the interior.
        const ScopedTimer timed(m_viscousTimer);
        viscous = m_viscous->solve(m_predicted, m_viscousWork);
        m_halo.exchange(m_predicted);
        m_boundary.fillVector(m_predicted);
    }
}

void FluidSolver::faceAccelerations(const Field& p, const Vec3& gravity, Field& out) const {
    const CubeLayout& L = m_state.layout();
    const Real invH = 1.0 / m_state.grid().dx();
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView pv = p.view(cube.local);
        const ConstFieldView rho = m_state.density.view(cube.local);
        const bool bodyForce = m_state.bodyForce.numCubes() > 0;
        for (int a = 0; a < L.dim; ++a) {
            const Axis e(a);
            const FieldView af = out.view(cube.local, a);
            const Real g = gravity[a];
            const ConstFieldView f =
                bodyForce ? m_state.bodyForce.view(cube.local, a) : ConstFieldView{};
            // Faces -1..n+1 along a (one beyond each end, for the neighbours'
            // cell accelerations in the Rhie-Chow interpolation).
            const int lo[3] = {-e.di, -e.dj, L.dim == 3 ? -e.dk : 0};
            const int hi[3] = {L.n + 2 * e.di, L.n + 2 * e.dj,
                               L.nz() + (L.dim == 3 ? 2 * e.dk : 0)};
            for (int k = lo[2]; k < hi[2]; ++k) {
                for (int j = lo[1]; j < hi[1]; ++j) {
                    for (int i = lo[0]; i < hi[0]; ++i) {
                        const int li = i - e.di, lj = j - e.dj, lk = k - e.dk;
                        const Real rhoF = 0.5 * (rho(li, lj, lk) + rho(i, j, k));
                        af(i, j, k) = g - (pv(i, j, k) - pv(li, lj, lk)) * invH / rhoF;
                        if (bodyForce) {
                            af(i, j, k) += 0.5 * (f(li, lj, lk) + f(i, j, k)) / rhoF;
                        }
                    }
                }
            }
        }
    });
    // A wall, slip or inflow face prescribes the normal velocity: no force acts
    // through it. The wall cell takes the acceleration of its inner face, which
    // keeps a hydrostatic pressure exactly in balance with gravity.
    forEachPrescribedBoundaryFace(
        m_state, m_boundary, [&](int cube, int a, int i, int j, int k, int inward) {
            const Axis e(a);
            const FieldView af = out.view(cube, a);
            af(i, j, k) = af(i + inward * e.di, j + inward * e.dj, k + inward * e.dk);
        });
}

void FluidSolver::faceVelocitiesFrom(const Field& cellVelocity, double dt) {
    const CubeLayout& L = m_state.layout();
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        for (int a = 0; a < L.dim; ++a) {
            const Axis e(a);
            const ConstFieldView us = cellVelocity.view(cube.local, a);
            const ConstFieldView af = m_faceAccel.cview(cube.local, a);
            const FieldView uf = m_state.faceVelocity.view(cube.local, a);
            // Faces 0..n along a: the cube's own low faces and its last high face.
            forEachFace(L, a, [&](int i, int j, int k) {
                const int li = i - e.di, lj = j - e.dj, lk = k - e.dk;
                // Rhie-Chow: take the cells' (face-averaged) acceleration
                // out of u* and put the face's own back in.
                const Real accelL = 0.5 * (af(li, lj, lk) + af(i, j, k));
                const Real accelR = 0.5 * (af(i, j, k) + af(i + e.di, j + e.dj, k + e.dk));
                uf(i, j, k) = 0.5 * (us(li, lj, lk) + us(i, j, k)) +
                              dt * (af(i, j, k) - 0.5 * (accelL + accelR));
            });
        }
    });
    // Where the boundary prescribes the normal velocity, U*_f is the face
    // average of u* and its ghost, i.e. u_b . n.
    forEachPrescribedBoundaryFace(m_state, m_boundary,
                                  [&](int cube, int a, int i, int j, int k, int) {
                                      const Axis e(a);
                                      const ConstFieldView us = cellVelocity.view(cube, a);
                                      m_state.faceVelocity.view(cube, a)(i, j, k) =
                                          0.5 * (us(i - e.di, j - e.dj, k - e.dk) + us(i, j, k));
                                  });
}

void FluidSolver::divergenceRhs(double dt) {
    faceDivergence(m_state.faceVelocity, 1.0 / (m_state.grid().dx() * dt), m_poissonRhs);
}

void FluidSolver::faceDivergence(const Field& faces, Real scale, Field& out) const {
    const CubeLayout& L = m_state.layout();
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const FieldView rhs = out.view(cube.local);
        // The views once per cube, not per cell (the third is unused in 2D).
        const ConstFieldView uf[3] = {faces.view(cube.local, 0), faces.view(cube.local, 1),
                                      faces.view(cube.local, L.dim - 1)};
        forEachCell(L, [&](int i, int j, int k) {
            Real div = 0.0;
            for (int a = 0; a < L.dim; ++a) {
                const Axis e(a);
                div += uf[a](i + e.di, j + e.dj, k + e.dk) - uf[a](i, j, k);
            }
            rhs(i, j, k) = div * scale;
        });
    });
}

FluidStepStats FluidSolver::balanceBodyForce() {
    FluidStepStats stats;
    if (m_gravity.isZero()) {
        return stats;
    }
    // div(g - grad p / rho_f) = 0 over the faces that carry a flux (a wall's
    // normal velocity is prescribed): the pressure the first step's
    // projection would otherwise have to find, inside the predictor's
    // viscous solve (crank_nicolson) as well as outside it.
    m_state.pressure.fill(0.0);
    faceAccelerations(m_state.pressure, m_gravity, m_faceAccel); // g on every face
    forEachPrescribedBoundaryFace(m_state, m_boundary,
                                  [&](int cube, int a, int i, int j, int k, int) {
                                      m_faceAccel.view(cube, a)(i, j, k) = 0.0;
                                  });
    faceDivergence(m_faceAccel, 1.0 / m_state.grid().dx(), m_poissonRhs);
    stats.poisson = m_poisson.solve(m_state.pressure, m_poissonRhs);
    return stats;
}

void FluidSolver::correct(double dt, const Vec3& gravity) {
    const CubeLayout& L = m_state.layout();
    const Real invH = 1.0 / m_state.grid().dx();
    // U_f = U*_f - dt/rho_f (grad dp)_f on every face; at walls dp's even
    // mirror makes the correction vanish, at outflow faces its odd mirror
    // gives the Dirichlet flux.
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView dp = m_state.pressureIncrement.cview(cube.local);
        const ConstFieldView rho = m_state.density.cview(cube.local);
        for (int a = 0; a < L.dim; ++a) {
            const Axis e(a);
            const FieldView uf = m_state.faceVelocity.view(cube.local, a);
            forEachFace(L, a, [&](int i, int j, int k) {
                const int li = i - e.di, lj = j - e.dj, lk = k - e.dk;
                const Real rhoF = 0.5 * (rho(li, lj, lk) + rho(i, j, k));
                uf(i, j, k) -= dt * invH / rhoF * (dp(i, j, k) - dp(li, lj, lk));
            });
        }
    });
    // p^{n+1} = p^n + dp, ghosts included (dp's are valid after the solve).
    std::vector<Real>& pressure = m_state.pressure.data();
    const std::vector<Real>& increment = m_state.pressureIncrement.data();
    for (std::size_t n = 0; n < pressure.size(); ++n) {
        pressure[n] += increment[n];
    }
    // u^{n+1} = u* + dt (a_c(p^{n+1}) - a_c(p^n)): the cell velocity changes
    // by the face-averaged change of acceleration (balanced-force form).
    faceAccelerations(m_state.pressure, gravity, m_faceAccelNew);
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        for (int a = 0; a < L.dim; ++a) {
            const Axis e(a);
            const ConstFieldView us = m_predicted.cview(cube.local, a);
            const ConstFieldView oldA = m_faceAccel.cview(cube.local, a);
            const ConstFieldView newA = m_faceAccelNew.cview(cube.local, a);
            const FieldView u = m_state.velocity.view(cube.local, a);
            forEachCell(L, [&](int i, int j, int k) {
                const int ri = i + e.di, rj = j + e.dj, rk = k + e.dk;
                u(i, j, k) = us(i, j, k) + 0.5 * dt *
                                               (newA(i, j, k) + newA(ri, rj, rk) - oldA(i, j, k) -
                                                oldA(ri, rj, rk));
            });
        }
    });
    m_halo.exchange(m_state.velocity);
    m_boundary.fillVector(m_state.velocity);
}

double FluidSolver::maxFaceDivergence() const {
    const CubeLayout& L = m_state.layout();
    const Real invH = 1.0 / m_state.grid().dx();
    Real worst = 0.0;
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        forEachCell(L, [&](int i, int j, int k) {
            Real div = 0.0;
            for (int a = 0; a < L.dim; ++a) {
                const Axis e(a);
                const ConstFieldView uf = m_state.faceVelocity.view(cube.local, a);
                div += uf(i + e.di, j + e.dj, k + e.dk) - uf(i, j, k);
            }
            worst = std::max(worst, std::abs(div * invH));
        });
    });
    return m_comm.max(worst);
}

ViscousStats FluidSolver::predict(double dt) {
    ViscousStats viscous;
    try {
        predictCells(dt, viscous); // u*: AB2 on advection, (viscous stress,) body force; CN viscous
        faceVelocitiesFrom(m_predicted, dt); // Rhie-Chow: U*_f from u* and p^n
        divergenceRhs(dt);                   // div U*_f / dt
    } catch (const NumericalError&) {
        showPredicted();
        throw;
    }
    return viscous;
}

PoissonStats FluidSolver::solvePressure() {
    try {
        return m_poisson.solve(m_state.pressureIncrement, m_poissonRhs);
    } catch (const NumericalError&) {
        showPredicted();
        throw;
    }
}

void FluidSolver::correct(double dt) {
    correct(dt, m_gravity);
}

// The failure state shows how far the step got: u = u*.
void FluidSolver::showPredicted() {
    m_state.velocity.data() = m_predicted.data();
}

FluidStepStats FluidSolver::projectVelocity() {
    // A unit pseudo-step from p = 0: u* = u, then the usual projection. The
    // pseudo-pressure is not a pressure of the flow, so p is reset after.
    m_state.pressure.fill(0.0);
    m_state.pressureIncrement.fill(0.0);
    m_faceAccel.fill(0.0);
    m_predicted.data() = m_state.velocity.data();
    faceVelocitiesFrom(m_predicted, 1.0);
    divergenceRhs(1.0);
    FluidStepStats stats;
    stats.poisson = m_poisson.solve(m_state.pressureIncrement, m_poissonRhs);
    correct(1.0, Vec3::Zero());
    m_state.pressure.fill(0.0);
    m_state.pressureIncrement.fill(0.0);
    return stats;
}

} // namespace cubefsi
