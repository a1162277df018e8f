#include "core/SolidModel.hpp"

#include "core/base/Error.hpp"
#include "particles/Seeding.hpp"
#include "particles/Shape.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace cubefsi {

namespace {

Shape shapeFromConfig(const ShapeConfig& c) {
    auto v = [](const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); };
    std::vector<Shape> parts;
    for (const ShapeConfig& p : c.parts) {
        parts.push_back(shapeFromConfig(p));
    }
    switch (c.kind) {
    case ShapeKind::Circle:
        return Shape::circle(c.center[0], c.center[1], c.radius);
    case ShapeKind::Sphere:
        return Shape::sphere(v(c.center), c.radius);
    case ShapeKind::Rectangle:
        return Shape::rectangle(c.lo[0], c.lo[1], c.hi[0], c.hi[1]);
    case ShapeKind::Box:
        return Shape::box(v(c.lo), v(c.hi));
    case ShapeKind::Slab:
        return Shape::slab(c.axis, c.from, c.to);
    case ShapeKind::Union:
        return Shape::unite(std::move(parts));
    case ShapeKind::Difference:
        return Shape::difference(std::move(parts));
    }
    throw InternalError("shapeFromConfig: unknown shape kind");
}

// The symmetric stress component a face of family a transmits in direction m.
int stressComponent(int a, int m) {
    if (a == m) {
        return a; // SigmaXX, SigmaYY, SigmaZZ
    }
    const int lo = std::min(a, m);
    const int hi = std::max(a, m);
    if (lo == 0 && hi == 1) {
        return SigmaXY;
    }
    if (lo == 1 && hi == 2) {
        return SigmaYZ;
    }
    return SigmaZX;
}

} // namespace

SolidModel::SolidModel(const CaseConfig& config, SimulationState& state, const Comm& comm, HaloExchanger& halo,
                       BoundaryFill& boundary)
    : m_config(config), m_state(state), m_comm(comm), m_halo(halo), m_boundary(boundary),
      m_transfer(state.grid(), state.partition()), m_migration(state.grid(), state.partition(), comm),
      m_dim(state.dimension()), m_tensorComponents(state.dimension() * state.dimension()),
      m_workLayout{state.dimension(), state.layout().n, 1},
      m_workHalo(state.grid(), state.partition(), comm, m_workLayout, 1),
      m_weight("solid_weight", m_workLayout, state.partition().numMyCubes(), 1),
      m_moments("solid_moments", m_workLayout, state.partition().numMyCubes(), 2 * state.dimension()),
      m_mask("solid_mask", m_workLayout, state.partition().numMyCubes(), 1),
      m_owner("solid_owner", m_workLayout, config.solids.size() > 1 ? state.partition().numMyCubes() : 0, 1),
      m_defGrad("deformation_gradient", m_workLayout, state.partition().numMyCubes(),
                state.dimension() * state.dimension()),
      m_bodyWeight("body_weight", m_workLayout,
                   config.solids.size() > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyMoments("body_moments", m_workLayout,
                    config.solids.size() > 1 ? state.partition().numMyCubes() : 0, 2 * state.dimension()),
      m_phiWeight("phi_weight", m_workLayout, state.partition().numMyCubes(), 1),
      m_faceWeight("face_weight", m_workLayout, state.partition().numMyCubes(), 1),
      m_faceValues("face_values", m_workLayout, state.partition().numMyCubes(), state.dimension()) {
    // The marker particles sample the mesh at offsets that change as the solid
    // moves; the transfers are then not adjoint to each other and a purely
    // elastic solid (mu_s = 0) has grid modes that grow from round-off
    // (measured in the Couette sandwich: rate ~2 per unit time at h = 1/32,
    // ~5 at 1/64; Eastwood 1987 describes the same anti-diffusion of shifted
    // particle quadrature). A Kelvin-Voigt damping alpha rho_s c_s h removes
    // them; it vanishes as O(h) and, relative to the elastic stress, is
    // alpha (omega h / c_s) for a motion of frequency omega.
    const double h = state.grid().dx();
    for (const SolidConfig& s : config.solids) {
        const double waveSpeed = std::sqrt(s.material.shearModulus / s.material.density);
        const double damping = config.artificialViscosity * s.material.density * waveSpeed * h;
        m_materials.push_back(
            Material{s.material.density, s.material.shearModulus, s.material.viscosity + damping});
    }
}

void SolidModel::initialise() {
    for (std::size_t b = 0; b < m_config.solids.size(); ++b) {
        const SolidConfig& s = m_config.solids[b];
        const Vec3 velocity(s.velocity[0], s.velocity[1], s.velocity[2]);
        seedBody(m_state.particles, m_state.grid(), m_state.partition(), shapeFromConfig(s.shape),
                 static_cast<int>(b), s.particlesPerCell, velocity);
    }
    if (m_state.particles.globalCount(m_comm) == 0) {
        throw InputError("solids: no particle was seeded; every body lies outside the domain or is thinner "
                         "than the particle spacing");
    }
    update();
}

double SolidModel::maxWaveSpeed() const {
    double c = 0.0;
    for (const Material& m : m_materials) {
        c = std::max(c, std::sqrt(m.shearModulus / m.density));
    }
    return c;
}

void SolidModel::sampleVelocity() {
    ParticleContainer& particles = m_state.particles;
    // Particle velocity: the projected face velocities (divergence-free), or
    // the paper's cell-centred velocity.
    if (m_config.particleVelocity == ParticleVelocity::Face) {
        m_halo.exchange(m_state.faceVelocity);
        m_boundary.fillFaceVector(m_state.faceVelocity);
        m_transfer.interpolateFaceVelocity(m_state.faceVelocity, particles, m_velocity);
    } else {
        m_transfer.interpolateCells(m_state.velocity, particles, m_velocity);
    }
}

void SolidModel::advect(double dt) {
    ParticleContainer& particles = m_state.particles;
    Real b0 = 1.0;
    Real b1 = 0.0;
    if (m_state.particleDtPrev > 0.0) {
        b0 = 1.0 + 0.5 * dt / m_state.particleDtPrev;
        b1 = 0.5 * dt / m_state.particleDtPrev;
    }
    const CubeGrid& grid = m_state.grid();
    const Vec3 lo = grid.lo();
    const Vec3 hi = grid.hi();
    const Real margin = 1e-9 * grid.dx();
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        for (int a = 0; a < m_dim; ++a) {
            const std::span<Real> x = set.x(a);
            const std::span<Real> vPrev = set.vPrev(a);
            const std::span<const Real> v = m_velocity.values(l, a);
            const bool wall = !grid.periodic(a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                x[p] += dt * (b0 * v[p] - b1 * vPrev[p]);
                // AB2 can overshoot a wall; a particle stays inside the domain.
                if (wall) {
                    x[p] = std::clamp(x[p], lo[a] + margin, hi[a] - margin);
                }
                vPrev[p] = v[p];
            }
        }
    }
    m_state.particleDtPrev = dt;
    const ScopedTimer timed(m_migrationTimer);
    migrate(particles, m_migration);
}

void SolidModel::update() {
    depositReferenceMap();        // W, mean displacement D_c, mean offset d_c; valid cells
    computeDeformationGradient(); // F = M_x (M_x - M_D)^-1 at valid cells
    extendDeformationGradient();  // two cells beyond the valid set
    particleStress();             // F at particles (masked), sigma_p = G (F F^T - I)
    faceStress();                 // sigma_f = (sum w sigma / sum w) min(phi_f, 1)
    volumeFractionAndMixture();   // phi, rho, mu (ghosts valid)
}

void SolidModel::depositBodyMoments(int body, Field& weight, Field& moments) {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    ParticleColumns columns(particles);
    for (int c = 0; c < 2 * d; ++c) {
        columns.addValues(m_frameX, c);
    }
    m_transfer.depositToCells(particles, columns, weight, moments, body);
    // sum w V x_local - x_c sum w V = sum w V (x_p - x_c), in the depositing
    // cube's frame, for every cell it wrote (interior and ghost layer 1).
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView w = static_cast<const Field&>(weight).view(cube);
        for (int a = 0; a < d; ++a) {
            const FieldView m = moments.view(cube, d + a);
            for (int k = d == 3 ? -1 : 0; k < L.nz() + (d == 3 ? 1 : 0); ++k) {
                for (int j = -1; j < L.n + 1; ++j) {
                    for (int i = -1; i < L.n + 1; ++i) {
                        const int idx[3] = {i, j, k};
                        m(i, j, k) -= (idx[a] + 0.5) * h * w(i, j, k);
                    }
                }
            }
        }
    }
    // Deposits beyond walls belong to no particle average: accumulate drops them.
    m_workHalo.accumulate({&weight, &moments});
}

void SolidModel::depositReferenceMap() {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    // Per particle: the displacement x - (X + wrapShift), and x in the frame of
    // its cube (so that offsets from cell centres are frame-free sums).
    m_frameX.resize(particles, 2 * d);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const Vec3 origin = m_state.grid().cubeLo(particles.cube(l));
        for (int a = 0; a < d; ++a) {
            const std::span<const Real> x = set.x(a);
            const std::span<const Real> X = set.refMap(a);
            const std::span<const Real> shift = set.wrapShift(a);
            const std::span<Real> disp = m_frameX.values(l, a);
            const std::span<Real> local = m_frameX.values(l, d + a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                disp[p] = x[p] - (X[p] + shift[p]);
                local[p] = x[p] - origin[a];
            }
        }
    }
    const int bodies = static_cast<int>(m_materials.size());
    if (bodies > 1) {
        m_owner.fill(0.0);
    }
    if (bodies == 1) {
        depositBodyMoments(kAllBodies, m_weight, m_moments);
    } else {
        // Bodies do not mix their reference maps: a cell takes the moments of
        // the body with the largest weight in it (the lowest index on a tie).
        m_weight.fill(0.0);
        m_moments.fill(0.0);
        for (int b = 0; b < bodies; ++b) {
            depositBodyMoments(b, m_bodyWeight, m_bodyMoments);
            for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
                const ConstFieldView wb = static_cast<const Field&>(m_bodyWeight).view(cube);
                const FieldView w = m_weight.view(cube);
                const FieldView owner = m_owner.view(cube);
                ConstFieldView from[6];
                FieldView to[6];
                for (int c = 0; c < 2 * d; ++c) {
                    from[c] = static_cast<const Field&>(m_bodyMoments).view(cube, c);
                    to[c] = m_moments.view(cube, c);
                }
                for (int k = 0; k < L.nz(); ++k) {
                    for (int j = 0; j < L.n; ++j) {
                        for (int i = 0; i < L.n; ++i) {
                            if (wb(i, j, k) <= w(i, j, k)) {
                                continue;
                            }
                            w(i, j, k) = wb(i, j, k);
                            owner(i, j, k) = b;
                            for (int c = 0; c < 2 * d; ++c) {
                                to[c](i, j, k) = from[c](i, j, k);
                            }
                        }
                    }
                }
            }
        }
    }
    const Real fullCell = std::pow(h, d);
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView w = static_cast<const Field&>(m_weight).view(cube);
        const FieldView mask = m_mask.view(cube);
        for (int c = 0; c < 2 * d; ++c) {
            const FieldView m = m_moments.view(cube, c);
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        m(i, j, k) = w(i, j, k) > 0.0 ? m(i, j, k) / w(i, j, k) : 0.0;
                        if (c == 0) {
                            mask(i, j, k) = w(i, j, k) >= 0.5 * fullCell ? 1.0 : 0.0;
                        }
                    }
                }
            }
        }
    }
    if (bodies > 1) {
        m_workHalo.exchange({&m_moments, &m_mask, &m_owner});
    } else {
        m_workHalo.exchange({&m_moments, &m_mask});
    }
    m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
}

void SolidModel::computeDeformationGradient() {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView mask = static_cast<const Field&>(m_mask).view(cube);
        // One body: every valid cell holds its map (no owner field).
        const bool severalBodies = m_materials.size() > 1;
        const ConstFieldView owner = severalBodies ? static_cast<const Field&>(m_owner).view(cube) : ConstFieldView{};
        const FieldView next = maskScratch().view(cube);
        ConstFieldView disp[3];
        ConstFieldView offset[3];
        FieldView F[9];
        for (int a = 0; a < d; ++a) {
            disp[a] = static_cast<const Field&>(m_moments).view(cube, a);
            offset[a] = static_cast<const Field&>(m_moments).view(cube, d + a);
        }
        for (int c = 0; c < m_tensorComponents; ++c) {
            F[c] = m_defGrad.view(cube, c);
        }
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    bool ok = mask(i, j, k) > 0.5;
                    Eigen::Matrix3d Mx = Eigen::Matrix3d::Identity();
                    Eigen::Matrix3d MD = Eigen::Matrix3d::Zero();
                    for (int b = 0; b < d && ok; ++b) {
                        const Axis e(b);
                        // A neighbour counts when it is valid and holds the same
                        // body's reference map (bodies are not differenced across).
                        auto sameBody = [&](int ii, int jj, int kk) {
                            return !severalBodies || owner(ii, jj, kk) == owner(i, j, k);
                        };
                        const bool plus = mask(i + e.di, j + e.dj, k + e.dk) > 0.5 &&
                                          sameBody(i + e.di, j + e.dj, k + e.dk);
                        const bool minus = mask(i - e.di, j - e.dj, k - e.dk) > 0.5 &&
                                           sameBody(i - e.di, j - e.dj, k - e.dk);
                        if (!plus && !minus) {
                            ok = false;
                            break;
                        }
                        // Central where both neighbours are valid, else one-sided.
                        const int ip = plus ? 1 : 0;
                        const int im = minus ? 1 : 0;
                        for (int a = 0; a < d; ++a) {
                            const Real dOffset = offset[a](i + ip * e.di, j + ip * e.dj, k + ip * e.dk) -
                                                 offset[a](i - im * e.di, j - im * e.dj, k - im * e.dk);
                            Mx(a, b) = (a == b ? (ip + im) * h : 0.0) + dOffset;
                            MD(a, b) = disp[a](i + ip * e.di, j + ip * e.dj, k + ip * e.dk) -
                                       disp[a](i - im * e.di, j - im * e.dj, k - im * e.dk);
                        }
                    }
                    Eigen::Matrix3d cellF = Eigen::Matrix3d::Identity();
                    if (ok) {
                        // X = x - D, so the differences of X are M_X = M_x - M_D,
                        // F^-1 = M_X M_x^-1 and F = M_x M_X^-1.
                        const Eigen::Matrix3d MX = Mx - MD;
                        const double det = MX.block(0, 0, d, d).determinant();
                        ok = std::abs(det) > 1e-12 * std::pow(h, d);
                        if (ok) {
                            cellF = Mx * MX.inverse();
                        }
                    }
                    next(i, j, k) = ok ? 1.0 : 0.0;
                    for (int r = 0; r < d; ++r) {
                        for (int c = 0; c < d; ++c) {
                            F[r * d + c](i, j, k) = ok ? cellF(r, c) : 0.0;
                        }
                    }
                }
            }
        }
    }
    std::swap(m_mask.data(), maskScratch().data());
}

void SolidModel::extendDeformationGradient() {
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    for (int pass = 0; pass < 2; ++pass) {
        m_workHalo.exchange({&m_defGrad, &m_mask});
        m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
        for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
            const ConstFieldView mask = static_cast<const Field&>(m_mask).view(cube);
            const FieldView next = maskScratch().view(cube);
            FieldView F[9];
            for (int c = 0; c < m_tensorComponents; ++c) {
                F[c] = m_defGrad.view(cube, c);
            }
            const int kr = d == 3 ? 1 : 0;
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        next(i, j, k) = mask(i, j, k);
                        if (mask(i, j, k) > 0.5) {
                            continue;
                        }
                        // Mean of the known neighbours (3x3[x3] block). Values
                        // of this pass's new cells are not read: they are
                        // written to F only for cells whose mask is still 0.
                        Real sum[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
                        int count = 0;
                        for (int dk = -kr; dk <= kr; ++dk) {
                            for (int dj = -1; dj <= 1; ++dj) {
                                for (int di = -1; di <= 1; ++di) {
                                    if (mask(i + di, j + dj, k + dk) > 0.5) {
                                        ++count;
                                        for (int c = 0; c < m_tensorComponents; ++c) {
                                            sum[c] += F[c](i + di, j + dj, k + dk);
                                        }
                                    }
                                }
                            }
                        }
                        if (count > 0) {
                            next(i, j, k) = 2.0; // extended in this pass
                            for (int c = 0; c < m_tensorComponents; ++c) {
                                F[c](i, j, k) = sum[c] / count;
                            }
                        }
                    }
                }
            }
        }
        std::swap(m_mask.data(), maskScratch().data());
    }
    m_workHalo.exchange({&m_defGrad, &m_mask});
    m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
}

void SolidModel::particleStress() {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    // F straight into the particles' work arrays (row-major d x d components).
    const long long unsupported =
        m_transfer.interpolateCellsMasked(m_defGrad, m_mask, particles, [&](int l, int c) {
            return particles.set(l).defGrad(ParticleSet::defGradIndex(c / d, c % d));
        });
    m_unsupported = m_comm.sum(unsupported);
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const std::span<const int> body = set.bodies();
        for (std::size_t p = 0; p < set.size(); ++p) {
            Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
            bool known = false;
            for (int r = 0; r < d; ++r) {
                for (int c = 0; c < d; ++c) {
                    F(r, c) = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                    known = known || F(r, c) != 0.0;
                }
            }
            if (!known) {
                F = Eigen::Matrix3d::Identity(); // no valid cell near: unstressed
            }
            const double G = m_materials[static_cast<std::size_t>(body[p])].shearModulus;
            const Eigen::Matrix3d sigma = G * (F * F.transpose() - Eigen::Matrix3d::Identity());
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    set.defGrad(ParticleSet::defGradIndex(r, c))[p] = F(r, c);
                }
            }
            set.sigma(SigmaXX)[p] = sigma(0, 0);
            set.sigma(SigmaYY)[p] = sigma(1, 1);
            set.sigma(SigmaZZ)[p] = sigma(2, 2);
            set.sigma(SigmaXY)[p] = sigma(0, 1);
            set.sigma(SigmaYZ)[p] = sigma(1, 2);
            set.sigma(SigmaZX)[p] = sigma(2, 0);
        }
    }
}

void SolidModel::faceStress() {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    const Real fullCell = std::pow(m_state.grid().dx(), d);
    for (int a = 0; a < d; ++a) {
        ParticleColumns columns(particles);
        for (int m = 0; m < d; ++m) {
            columns.addStress(stressComponent(a, m));
        }
        m_transfer.depositToFaces(a, particles, columns, m_faceWeight, m_faceValues);
        m_transfer.completeDeposit(m_workHalo, DepositFields{&m_faceWeight, &m_faceValues, a});
        const Axis e(a);
        for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
            const int id = m_state.partition().myCubes()[static_cast<std::size_t>(cube)];
            const bool lowWall = m_state.grid().isBoundaryFace(id, 2 * a);
            const bool highWall = m_state.grid().isBoundaryFace(id, 2 * a + 1);
            const ConstFieldView w = static_cast<const Field&>(m_faceWeight).view(cube);
            // Faces 0..n along a (face n: the high wall's, or filled from the
            // neighbour by the exchange below).
            const int ni = L.n + e.di;
            const int nj = L.n + e.dj;
            const int nk = L.nz() + (d == 3 ? e.dk : 0);
            for (int m = 0; m < d; ++m) {
                const ConstFieldView q = static_cast<const Field&>(m_faceValues).view(cube, m);
                const FieldView out = m_state.solidStress.view(cube, a * d + m);
                for (int k = 0; k < nk; ++k) {
                    for (int j = 0; j < nj; ++j) {
                        for (int i = 0; i < ni; ++i) {
                            const int along = e.di * i + e.dj * j + e.dk * k;
                            // A wall face has half a control volume in the domain.
                            const bool wallFace = (along == 0 && lowWall) || (along == L.n && highWall);
                            const Real wi = w(i, j, k);
                            const Real phi = wi / (wallFace ? 0.5 * fullCell : fullCell);
                            out(i, j, k) = wi > 0.0 ? q(i, j, k) / wi * std::min(phi, 1.0) : 0.0;
                        }
                    }
                }
            }
        }
    }
    m_halo.exchange(m_state.solidStress);
}

void SolidModel::volumeFractionAndMixture() {
    const ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const Real fullCell = std::pow(m_state.grid().dx(), m_dim);
    const double rhoF = m_config.fluid.density;
    const double muF = m_config.fluid.viscosity;
    const CellKernel kernel = m_config.volumeFractionKernel == VolumeFractionKernel::Quadratic
                                  ? CellKernel::QuadraticBSpline
                                  : CellKernel::Tent;
    m_state.volumeFraction.fill(0.0);
    m_state.density.fill(0.0);   // sum_b phi_b rho_b, then the mixture
    m_state.viscosity.fill(0.0); // sum_b phi_b mu_b, then the mixture
    for (std::size_t b = 0; b < m_materials.size(); ++b) {
        m_transfer.depositToCells(particles, m_phiWeight, static_cast<int>(b), kernel);
        m_transfer.completeDeposit(m_workHalo, DepositFields{&m_phiWeight, nullptr, kCellCentred});
        const Material& mat = m_materials[b];
        for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
            const ConstFieldView w = static_cast<const Field&>(m_phiWeight).view(cube);
            const FieldView phi = m_state.volumeFraction.view(cube);
            const FieldView rho = m_state.density.view(cube);
            const FieldView mu = m_state.viscosity.view(cube);
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        const Real phiB = w(i, j, k) / fullCell;
                        phi(i, j, k) += phiB;
                        rho(i, j, k) += phiB * mat.density;
                        mu(i, j, k) += phiB * mat.viscosity;
                    }
                }
            }
        }
    }
    // Mixture with the solid fraction clipped at 1 (an over-full cell is solid).
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView phi = static_cast<const Field&>(m_state.volumeFraction).view(cube);
        const FieldView rho = m_state.density.view(cube);
        const FieldView mu = m_state.viscosity.view(cube);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const Real total = phi(i, j, k);
                    const Real scale = total > 1.0 ? 1.0 / total : 1.0;
                    rho(i, j, k) = (1.0 - total * scale) * rhoF + scale * rho(i, j, k);
                    mu(i, j, k) = (1.0 - total * scale) * muF + scale * mu(i, j, k);
                }
            }
        }
    }
    m_halo.exchange({&m_state.volumeFraction, &m_state.density, &m_state.viscosity});
    m_boundary.fillScalar(m_state.volumeFraction, ScalarBoundary::ZeroGradient);
    m_boundary.fillScalar(m_state.density, ScalarBoundary::ZeroGradient);
    m_boundary.fillScalar(m_state.viscosity, ScalarBoundary::ZeroGradient);
}

void SolidModel::referenceMapAtCells(Field& out) const {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const Vec3 lo = m_state.grid().cubeLo(m_state.partition().myCubes()[static_cast<std::size_t>(cube)]);
        const ConstFieldView w = m_weight.view(cube);
        for (int a = 0; a < m_dim; ++a) {
            const ConstFieldView disp = m_moments.view(cube, a);
            const ConstFieldView offset = m_moments.view(cube, m_dim + a);
            const FieldView X = out.view(cube, a);
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        const int idx[3] = {i, j, k};
                        const Real centre = lo[a] + (idx[a] + 0.5) * h;
                        X(i, j, k) = w(i, j, k) > 0.0 ? centre + offset(i, j, k) - disp(i, j, k) : 0.0;
                    }
                }
            }
        }
    }
}

SolidDiagnostics SolidModel::diagnostics() const {
    SolidDiagnostics out;
    const ParticleContainer& particles = m_state.particles;
    const std::size_t nb = m_materials.size();
    // Per body: volume, volume-weighted position and velocity, count.
    std::vector<double> sums(nb * 8, 0.0);
    std::vector<double> detF;
    double maxStress = 0.0;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const std::size_t b = static_cast<std::size_t>(set.bodies()[p]);
            const double V = set.volume()[p];
            sums[b * 8 + 0] += V;
            for (int a = 0; a < 3; ++a) {
                sums[b * 8 + 1 + static_cast<std::size_t>(a)] += V * (set.x(a)[p] - set.wrapShift(a)[p]);
                sums[b * 8 + 4 + static_cast<std::size_t>(a)] += V * set.vPrev(a)[p];
            }
            sums[b * 8 + 7] += 1.0;
            Eigen::Matrix3d F;
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    F(r, c) = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                }
            }
            detF.push_back(F.determinant());
            double s2 = 0.0;
            for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
                const double s = set.sigma(c)[p];
                s2 += (c < 3 ? 1.0 : 2.0) * s * s;
            }
            maxStress = std::max(maxStress, std::sqrt(s2));
        }
    }
    std::vector<double> global(sums.size());
    MPI_Allreduce(sums.data(), global.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM, m_comm.raw());
    for (std::size_t b = 0; b < nb; ++b) {
        SolidBodyDiagnostics d;
        d.particleVolume = global[b * 8];
        d.particles = static_cast<long long>(global[b * 8 + 7]);
        if (d.particleVolume > 0.0) {
            d.centroid = Vec3(global[b * 8 + 1], global[b * 8 + 2], global[b * 8 + 3]) / d.particleVolume;
            d.meanVelocity = Vec3(global[b * 8 + 4], global[b * 8 + 5], global[b * 8 + 6]) / d.particleVolume;
        }
        out.bodies.push_back(d);
    }
    // Mesh volumes.
    const CubeLayout& L = m_state.layout();
    const Real cell = std::pow(m_state.grid().dx(), m_dim);
    double mesh = 0.0, clipped = 0.0, solid = 0.0, overfull = 0.0;
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView phi = m_state.volumeFraction.view(cube);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const double f = phi(i, j, k);
                    mesh += f * cell;
                    clipped += std::min(f, 1.0) * cell;
                    if (f > 0.5) {
                        solid += 1.0;
                        overfull += f > 1.05 ? 1.0 : 0.0;
                    }
                }
            }
        }
    }
    out.meshVolume = m_comm.sum(mesh);
    out.clippedMeshVolume = m_comm.sum(clipped);
    const double solidCells = m_comm.sum(solid);
    out.overfullFraction = solidCells > 0.0 ? m_comm.sum(overfull) / solidCells : 0.0;
    out.maxStress = m_comm.max(maxStress);
    // det F percentiles over all particles (gathered: diagnostics are occasional).
    int mine = static_cast<int>(detF.size());
    std::vector<int> counts(static_cast<std::size_t>(m_comm.size()));
    MPI_Allgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, m_comm.raw());
    std::vector<int> displs(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r) {
        displs[r] = displs[r - 1] + counts[r - 1];
    }
    std::vector<double> all(static_cast<std::size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(detF.data(), mine, MPI_DOUBLE, all.data(), counts.data(), displs.data(), MPI_DOUBLE,
                   m_comm.raw());
    if (!all.empty()) {
        std::sort(all.begin(), all.end());
        out.detFMin = all.front();
        out.detFMax = all.back();
        out.detFP01 = all[static_cast<std::size_t>(0.01 * static_cast<double>(all.size() - 1))];
        out.detFP99 = all[static_cast<std::size_t>(0.99 * static_cast<double>(all.size() - 1))];
        out.detFOutside = std::count_if(all.begin(), all.end(), [](double v) { return v < 0.5 || v > 2.0; });
    }
    return out;
}

} // namespace cubefsi
