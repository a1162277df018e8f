#include "core/solid/SolidModel.hpp"

#include "core/base/Ab2.hpp"
#include "core/base/ExactSum.hpp"
#include "core/base/Error.hpp"
#include "core/state/SolidSeeding.hpp"
#include "cube/CellLoops.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cubefsi {

namespace {

// The stress deposited as (sum w V sigma_p, sum w V) normalised inside the
// solid: the weighted mean of the particles' stress, scaled by the covered
// fraction min(weight / full, 1) where the solid is partial; zero where no
// particle reaches. Both stress transfers use it.
inline Real normalisedInSolid(Real sum, Real weight, Real full) {
    return weight > 0.0 ? sum / weight * std::min(weight / full, 1.0) : 0.0;
}

// Cubes to allocate for a field only one stress transfer uses: all of this
// rank's when the case runs that transfer, none otherwise.
int cubesFor(StressTransfer user, const CaseConfig& config, const SimulationState& state) {
    return config.solidModel.stressTransfer == user ? state.partition().numMyCubes() : 0;
}

} // namespace

double elasticWaveSpeed(const MaterialConfig& material) {
    return std::sqrt(material.shearModulus / material.density);
}

double dampedSolidViscosity(const MaterialConfig& material, double artificialViscosity, double h) {
    return material.viscosity + artificialViscosity * material.density * elasticWaveSpeed(material) * h;
}

SolidModel::SolidModel(const CaseConfig& config, SimulationState& state, const Comm& comm, HaloExchanger& halo,
                       BoundaryFill& boundary)
    : m_config(config), m_state(state), m_comm(comm), m_halo(halo), m_boundary(boundary),
      m_transfer(state.grid(), state.partition()), m_migration(state.grid(), state.partition(), comm),
      m_dim(state.dimension()),
      m_workLayout{state.dimension(), state.layout().n, 1},
      m_workHalo(state.grid(), state.partition(), comm, m_workLayout, 1),
      m_deformation(config, state, m_workLayout, m_workHalo, boundary, m_transfer),
      m_cellWeight("cell_weight", m_workLayout, state.partition().numMyCubes(), 1),
      // Only the face transfer needs these (4 components in 3D: ~39 B per cell).
      m_faceWeight("face_weight", m_workLayout, cubesFor(StressTransfer::Faces, config, state), 1),
      m_faceValues("face_values", m_workLayout, cubesFor(StressTransfer::Faces, config, state),
                   state.dimension()),
      // Only the cell transfer needs it (6 components in 3D: ~58 B per cell).
      m_cellStress("cell_stress", m_workLayout, cubesFor(StressTransfer::Cells, config, state),
                   state.dimension() * (state.dimension() + 1) / 2),
      m_roughness(config, state, m_workLayout, m_workHalo, boundary, m_transfer), m_contact(config, state),
      // Two cells: beyond the quadratic B-spline's 1.5 (BodyGroups' contract).
      m_groups(state.grid(), static_cast<int>(config.solids.size()), 2.0 * state.grid().dx()),
      m_contactFraction("contact_fraction", m_workLayout, state.partition().numMyCubes(), 1),
      m_cellWall(config, state),
      m_contactGroupFraction("contact_group_fraction", m_workLayout,
                             config.contact.enabled && config.contact.walls == WallContact::Cells &&
                                     config.solids.size() > 1
                                 ? state.partition().numMyCubes()
                                 : 0,
                             1) {
    if (config.contact.enabled) {
        m_state.bodyForce = Field("body_force", state.layout(), state.partition().numMyCubes(), state.dimension());
    }
    // The marker particles sample the mesh at offsets that change as the solid
    // moves; the transfers are then not adjoint to each other and a purely
    // elastic solid (mu_s = 0) has grid modes that grow from round-off
    // (measured in the Couette sandwich: rate ~2 per unit time at h = 1/32,
    // ~5 at 1/64; Eastwood 1987 describes the same anti-diffusion of shifted
    // particle quadrature). A Kelvin-Voigt damping alpha rho_s c_s h removes
    // them; it vanishes as O(h) and, relative to the elastic stress, is
    // alpha (omega h / c_s) for a motion of frequency omega.
    if (config.solidModel.deformation == DeformationModel::VelocityGradient) {
        m_gradientModel = std::make_unique<VelocityGradientModel>(state, m_workLayout, m_workHalo, boundary, m_transfer);
    }
    const double h = state.grid().dx();
    for (const SolidConfig& s : config.solids) {
        m_materials.push_back(Material{s.material.density, s.material.shearModulus,
                                       dampedSolidViscosity(s.material, config.solidModel.artificialViscosity, h)});
    }
}

void SolidModel::initialise() {
    seedSolids(m_config, m_state.grid(), m_state.partition(), m_state.particles);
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
    const ParticleVelocity kind = m_config.solidModel.particleVelocity;
    if (kind == ParticleVelocity::Face || kind == ParticleVelocity::SolidFace) {
        m_halo.exchange(m_state.faceVelocity);
        m_boundary.fillFaceVector(m_state.faceVelocity);
        if (kind == ParticleVelocity::SolidFace) { // phi's ghosts are valid (volumeFractionAndMixture)
            m_transfer.interpolateFaceVelocitySolidWeighted(m_state.faceVelocity, m_state.volumeFraction, particles,
                                                            m_velocity);
        } else {
            m_transfer.interpolateFaceVelocity(m_state.faceVelocity, particles, m_velocity);
        }
    } else {
        m_transfer.interpolateCells(m_state.velocity, particles, m_velocity);
    }
    if (m_gradientModel) {
        m_gradientModel->sampleGradient(); // a cube's own faces 0..n are valid after the correction
    }
}

void SolidModel::moveParticles(double dt) {
    ParticleContainer& particles = m_state.particles;
    const Ab2Weights ab2 = ab2Weights(dt, m_state.particleDtPrev);
    const Real b0 = ab2.current;
    const Real b1 = ab2.previous;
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
    if (m_gradientModel) {
        m_gradientModel->advance(dt, ab2);
    }
    m_state.particleDtPrev = dt;
    ++m_moves;
}

void SolidModel::migrateParticles() { migrate(m_state.particles, m_migration); }

void SolidModel::referenceMapToCells() {
    if (usesReferenceMap()) {
        m_deformation.referenceMapToCells(bodyGroups());
    }
}

const BodyGroups& SolidModel::bodyGroups() const {
    if (m_groupsMoves != m_moves && m_materials.size() > 1) {
        m_groups.update(m_state.particles, m_comm);
        m_groupsMoves = m_moves;
    }
    return m_groups;
}

// m_cellWeight is scratch here and in cellStressToFaces(); the volume fraction
// refills it last (solidToMesh).
void SolidModel::deformationGradientAtCells() {
    if (usesReferenceMap()) {
        m_deformation.differentiate(m_cellWeight);
    }
}

void SolidModel::solidToMesh() {
    if (m_config.solidModel.stressTransfer == StressTransfer::Cells) {
        cellStressToFaces(); // sigma_c = (sum w sigma / sum w) min(phi_c, 1); faces: mean of two cells
    } else {
        faceStress();        // sigma_f = (sum w sigma / sum w) min(phi_f, 1)
    }
    if (m_config.contact.enabled) {
        contactForceToMesh();
    }
    volumeFractionAndMixture(); // phi, rho, mu (ghosts valid)
}

void SolidModel::update() {
    m_contactMoves = -1; // the particles may have been changed without a move
    m_groupsMoves = -1;
    referenceMapToCells();
    deformationGradientAtCells();
    particleStress();
    solidToMesh();
}

void SolidModel::particleStress() {
    if (usesReferenceMap()) {
        stressFromReferenceMap();
    } else {
        stressFromCauchyGreen();
    }
}

namespace {

// sigma = G (B - I) into the particle's stress work array.
void storeStress(ParticleSet& set, std::size_t p, double G, const Eigen::Matrix3d& B) {
    set.sigma(SigmaXX)[p] = G * (B(0, 0) - 1.0);
    set.sigma(SigmaYY)[p] = G * (B(1, 1) - 1.0);
    set.sigma(SigmaZZ)[p] = G * (B(2, 2) - 1.0);
    set.sigma(SigmaXY)[p] = G * B(0, 1);
    set.sigma(SigmaYZ)[p] = G * B(1, 2);
    set.sigma(SigmaZX)[p] = G * B(2, 0);
}

} // namespace

void SolidModel::stressFromReferenceMap() {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    // F straight into the particles' work arrays (row-major d x d components).
    const long long unsupported =
        m_transfer.interpolateCellsMasked(m_deformation.values(), m_deformation.mask(), particles, [&](int l, int c) {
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
            const Eigen::Matrix3d B = F * F.transpose();
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    set.defGrad(ParticleSet::defGradIndex(r, c))[p] = F(r, c);
                }
                for (int c = r; c < 3; ++c) {
                    set.leftCauchyGreen(stressIndex(r, c))[p] = B(r, c);
                }
            }
            storeStress(set, p, m_materials[static_cast<std::size_t>(body[p])].shearModulus, B);
        }
    }
}

void SolidModel::stressFromCauchyGreen() {
    ParticleContainer& particles = m_state.particles;
    m_unsupported = 0; // every particle has its own B
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        const std::span<const int> body = set.bodies();
        for (std::size_t p = 0; p < set.size(); ++p) {
            Eigen::Matrix3d B;
            for (int r = 0; r < 3; ++r) {
                for (int c = r; c < 3; ++c) {
                    B(r, c) = B(c, r) = set.leftCauchyGreen(stressIndex(r, c))[p];
                }
            }
            // F with F F^T = B: the lower Cholesky factor (B is symmetric
            // positive definite while the motion is); zero otherwise, so
            // det F = 0 in the diagnostics flags the particle.
            const Eigen::LLT<Eigen::Matrix3d> factor(B);
            const Eigen::Matrix3d F =
                factor.info() == Eigen::Success ? Eigen::Matrix3d(factor.matrixL()) : Eigen::Matrix3d::Zero();
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    set.defGrad(ParticleSet::defGradIndex(r, c))[p] = F(r, c);
                }
            }
            storeStress(set, p, m_materials[static_cast<std::size_t>(body[p])].shearModulus, B);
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
            columns.addStress(stressIndex(a, m));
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
            for (int m = 0; m < d; ++m) {
                const ConstFieldView q = static_cast<const Field&>(m_faceValues).view(cube, m);
                const FieldView out = m_state.solidStress.view(cube, a * d + m);
                forEachFace(L, a, [&](int i, int j, int k) {
                    const int along = e.di * i + e.dj * j + e.dk * k;
                    // A wall face has half a control volume in the domain.
                    const bool wallFace = (along == 0 && lowWall) || (along == L.n && highWall);
                    out(i, j, k) = normalisedInSolid(q(i, j, k), w(i, j, k),
                                                     wallFace ? 0.5 * fullCell : fullCell);
                });
            }
        }
    }
    m_halo.exchange(m_state.solidStress);
}

void SolidModel::cellStressToFaces() {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    const Real fullCell = std::pow(m_state.grid().dx(), d);
    // Each symmetric component is deposited once; slot[a][m] is where sigma_am is.
    ParticleColumns columns(particles);
    int slot[3][3];
    int unique = 0;
    for (int a = 0; a < d; ++a) {
        for (int m = a; m < d; ++m) {
            columns.addStress(stressIndex(a, m));
            slot[a][m] = slot[m][a] = unique++;
        }
    }
    m_transfer.depositToCells(particles, columns, m_cellWeight, m_cellStress);
    m_transfer.completeDeposit(m_workHalo, DepositFields{&m_cellWeight, &m_cellStress, kCellCentred});
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView w = static_cast<const Field&>(m_cellWeight).view(cube);
        for (int c = 0; c < unique; ++c) {
            const FieldView q = m_cellStress.view(cube, c);
            forEachCell(L, [&](int i, int j, int k) {
                q(i, j, k) = normalisedInSolid(q(i, j, k), w(i, j, k), fullCell);
            });
        }
    }
    // Beyond a wall the stress mirrors evenly: a wall face carries the stress
    // of the cell next to it (the deposits there were folded back already).
    m_workHalo.exchange(m_cellStress);
    m_boundary.fillScalar(m_cellStress, ScalarBoundary::ZeroGradient, 1);
    // Face value = mean of the two cells: the compact divergence of it is the
    // central divergence of the cell stress, the adjoint of the central
    // differences that give F.
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        for (int a = 0; a < d; ++a) {
            const Axis e(a);
            for (int m = 0; m < d; ++m) {
                const ConstFieldView q = static_cast<const Field&>(m_cellStress).view(cube, slot[a][m]);
                const FieldView out = m_state.solidStress.view(cube, a * d + m);
                forEachFace(L, a, [&](int i, int j, int k) {
                    out(i, j, k) = 0.5 * (q(i, j, k) + q(i - e.di, j - e.dj, k - e.dk));
                });
            }
        }
    }
    // No exchange: every face a cube's momentum balance reads (its own faces
    // 0..n along each axis) was just computed from valid cell ghosts.
}

void SolidModel::volumeFractionAndMixture() {
    const CubeLayout& L = m_state.layout();
    const Real fullCell = std::pow(m_state.grid().dx(), m_dim);
    const double rhoF = m_config.fluid.density;
    const double muF = m_config.fluid.viscosity;
    const bool contact = m_config.contact.enabled;
    m_state.volumeFraction.fill(0.0);
    m_state.density.fill(0.0);   // sum_b phi_b rho_b, then the mixture
    m_state.viscosity.fill(0.0); // sum_b phi_b mu_b, then the mixture
    const auto numCubes = static_cast<std::size_t>(m_state.partition().numMyCubes());
    m_bodyClippedVolume.assign(m_materials.size(), std::vector<double>(numCubes, 0.0));
    const bool severalBodies = m_materials.size() > 1;
    const BodyGroups& groups = bodyGroups();
    const Real h = m_state.grid().dx();
    const int numGroups = severalBodies ? groups.numGroups() : 1;
    for (int g = 0; g < numGroups; ++g) {
        depositBodyVolume(severalBodies ? BodySelection(groups.groupOfBody(), g) : BodySelection(kAllBodies));
        for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
            const Vec3 lo = m_state.grid().cubeLo(m_state.partition().myCubes()[static_cast<std::size_t>(cube)]);
            const ConstFieldView w = static_cast<const Field&>(m_cellWeight).view(cube);
            const FieldView phi = m_state.volumeFraction.view(cube);
            const FieldView rho = m_state.density.view(cube);
            const FieldView mu = m_state.viscosity.view(cube);
            FieldView force[3];
            for (int a = 0; a < (contact ? m_dim : 0); ++a) {
                force[a] = m_state.bodyForce.view(cube, a);
            }
            int body = severalBodies ? groups.members(g).front() : 0;
            forEachCell(L, [&](int i, int j, int k) {
                if (w(i, j, k) <= 0.0) {
                    return;
                }
                if (severalBodies) {
                    body = groups.depositingBody(g, lo + Vec3(i + 0.5, j + 0.5, k + 0.5) * h, body);
                }
                const auto b = static_cast<std::size_t>(body);
                const Material& mat = m_materials[b];
                const Real phiB = w(i, j, k) / fullCell;
                phi(i, j, k) += phiB;
                rho(i, j, k) += phiB * mat.density;
                mu(i, j, k) += phiB * mat.viscosity;
                m_bodyClippedVolume[b][static_cast<std::size_t>(cube)] += std::min(phiB, 1.0) * fullCell;
                // The body's contact force with the shape of its excess
                // weight (rho - rho_f = phi_b (rho_b - rho_f)): a body held
                // up by it is in hydrostatic balance cell by cell.
                for (int a = 0; a < (contact ? m_dim : 0); ++a) {
                    force[a](i, j, k) += m_contactPerVolume[b][a] * w(i, j, k) / fullCell;
                }
            });
        }
    }
    // Mixture with the solid fraction clipped at 1 (an over-full cell is solid).
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView phi = static_cast<const Field&>(m_state.volumeFraction).view(cube);
        const FieldView rho = m_state.density.view(cube);
        const FieldView mu = m_state.viscosity.view(cube);
        forEachCell(L, [&](int i, int j, int k) {
            const Real total = phi(i, j, k);
            const Real scale = total > 1.0 ? 1.0 / total : 1.0;
            rho(i, j, k) = (1.0 - total * scale) * rhoF + scale * rho(i, j, k);
            mu(i, j, k) = (1.0 - total * scale) * muF + scale * mu(i, j, k);
        });
    }
    std::vector<Field*> mixture{&m_state.volumeFraction, &m_state.density, &m_state.viscosity};
    if (contact) {
        mixture.push_back(&m_state.bodyForce);
    }
    m_halo.exchange(mixture);
    for (Field* f : mixture) {
        m_boundary.fillScalar(*f, ScalarBoundary::ZeroGradient);
    }
}

CellKernel SolidModel::volumeFractionKernel() const {
    return m_config.solidModel.volumeFractionKernel == VolumeFractionKernel::Quadratic ? CellKernel::QuadraticBSpline
                                                                                       : CellKernel::Tent;
}

void SolidModel::depositBodyVolume(BodySelection select) {
    m_transfer.depositToCells(m_state.particles, m_cellWeight, select, volumeFractionKernel());
    m_transfer.completeDeposit(m_workHalo, DepositFields{&m_cellWeight, nullptr, kCellCentred});
}

void SolidModel::depositFraction(BodySelection select, Field& phi) const {
    m_transfer.depositToCells(m_state.particles, phi, select, volumeFractionKernel());
    m_transfer.completeDeposit(m_workHalo, DepositFields{&phi, nullptr, kCellCentred});
    const Real invCell = 1.0 / std::pow(m_state.grid().dx(), m_dim);
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const FieldView v = phi.view(cube);
        forEachCell(m_state.layout(), [&](int i, int j, int k) { v(i, j, k) *= invCell; });
    }
}

void SolidModel::evaluateContact() const {
    if (m_contactMoves == m_moves) {
        return;
    }
    // The solid fraction of all bodies at the particles, from their own
    // positions (not the last phi on the mesh, which a restart does not hold).
    depositFraction(kAllBodies, m_contactFraction);
    m_workHalo.exchange({&m_contactFraction});
    m_boundary.fillScalar(m_contactFraction, ScalarBoundary::ZeroGradient);
    m_transfer.interpolateCells(m_contactFraction, m_state.particles, m_particleFraction);
    m_contact.evaluate(m_comm, m_particleFraction);
    if (m_config.contact.enabled && m_config.contact.walls == WallContact::Cells) {
        m_contact.addWallForces(cellWallForces());
    }
    m_contactMoves = m_moves;
}

std::vector<Vec3> SolidModel::cellWallForces() const {
    const std::size_t bodies = m_materials.size();
    std::vector<ExactSum> sums(3 * bodies);
    if (bodies == 1) {
        m_cellWall.add(m_contactFraction, m_contactFraction, nullptr, 0, sums);
    } else {
        // Each body's share, a group's deposit at a time (BodyGroups),
        // skipping groups that cannot reach the wall rows.
        const BodyGroups& groups = bodyGroups();
        for (int g = 0; g < groups.numGroups(); ++g) {
            const std::span<const int> members = groups.members(g);
            if (std::none_of(members.begin(), members.end(),
                             [&](int b) { return m_cellWall.reachesRows(groups.boxLo(b), groups.boxHi(b)); })) {
                continue;
            }
            depositFraction(BodySelection(groups.groupOfBody(), g), m_contactGroupFraction);
            m_cellWall.add(m_contactFraction, m_contactGroupFraction, &groups, g, sums);
        }
    }
    const std::vector<double> total = m_comm.sumExactly(sums);
    std::vector<Vec3> forces(bodies, Vec3::Zero());
    for (std::size_t b = 0; b < bodies; ++b) {
        forces[b] = Vec3(total[3 * b], total[3 * b + 1], total[3 * b + 2]);
    }
    return forces;
}

void SolidModel::contactForceToMesh() {
    evaluateContact();
    const ParticleContainer& particles = m_state.particles;
    // Each body's volume, summed exactly: the same on every partition. The
    // deposit of phi_b conserves it, so (F_b / V_b) phi_b carries F_b in all.
    std::vector<ExactSum> sums(m_materials.size());
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            sums[static_cast<std::size_t>(set.bodies()[p])].add(set.volume()[p]);
        }
    }
    const std::vector<double> volume = m_comm.sumExactly(sums);
    m_contactPerVolume.assign(m_materials.size(), Vec3::Zero());
    for (std::size_t b = 0; b < m_materials.size(); ++b) {
        if (volume[b] > 0.0) {
            m_contactPerVolume[b] = m_contact.forces()[b] / volume[b];
        }
    }
    m_state.bodyForce.fill(0.0); // volumeFractionAndMixture() adds each body's share
}

void SolidModel::imposeBodyVelocities(Field& velocity) {
    const CubeLayout& L = m_state.layout();
    const Real fullCell = std::pow(m_state.grid().dx(), m_dim);
    const int numCubes = m_state.partition().numMyCubes();
    const double rhoF = m_config.fluid.density;
    // The momentum of the mixture, rho u = (1 - phi) rho_f u_f + sum_b phi_b
    // rho_b u_b (phi clipped at 1 as in rho), over its density rho: the
    // mixture velocity is the mass-averaged one.
    for (int cube = 0; cube < numCubes; ++cube) {
        const ConstFieldView phi = static_cast<const Field&>(m_state.volumeFraction).view(cube);
        const ConstFieldView rho = static_cast<const Field&>(m_state.density).view(cube);
        for (int a = 0; a < m_dim; ++a) {
            const FieldView u = velocity.view(cube, a);
            forEachCell(L, [&](int i, int j, int k) {
                u(i, j, k) *= (1.0 - std::min(phi(i, j, k), 1.0)) * rhoF / rho(i, j, k);
            });
        }
    }
    for (std::size_t b = 0; b < m_config.solids.size(); ++b) {
        const std::array<double, 3>& ub = m_config.solids[b].velocity;
        if (ub == std::array<double, 3>{0.0, 0.0, 0.0}) {
            continue;
        }
        depositBodyVolume(static_cast<int>(b));
        const double rhoB = m_materials[b].density;
        for (int cube = 0; cube < numCubes; ++cube) {
            const ConstFieldView w = static_cast<const Field&>(m_cellWeight).view(cube);
            const ConstFieldView phi = static_cast<const Field&>(m_state.volumeFraction).view(cube);
            const ConstFieldView rho = static_cast<const Field&>(m_state.density).view(cube);
            for (int a = 0; a < m_dim; ++a) {
                const FieldView u = velocity.view(cube, a);
                forEachCell(L, [&](int i, int j, int k) {
                    const Real total = phi(i, j, k);
                    const Real scale = total > 1.0 ? 1.0 / total : 1.0;
                    const Real phiB = scale * w(i, j, k) / fullCell;
                    u(i, j, k) += phiB * rhoB / rho(i, j, k) * ub[static_cast<std::size_t>(a)];
                });
            }
        }
    }
}

void SolidModel::referenceMapAtCells(Field& out) const { m_deformation.referenceMapAtCells(out); }

StressQuality SolidModel::stressQuality() const { return m_roughness.measure(m_comm); }

SolidDiagnostics SolidModel::diagnostics() const {
    SolidDiagnostics out;
    const ParticleContainer& particles = m_state.particles;
    const std::size_t nb = m_materials.size();
    // Per body: volume, volume-weighted position and velocity (exact sums, so
    // the monitors do not depend on which rank holds which particle: they
    // stay bit for bit the same when the partition changes), and the count.
    constexpr std::size_t kSums = 7;
    std::vector<ExactSum> sums(nb * kSums);
    std::vector<long long> bodyCounts(nb, 0);
    std::vector<double> detF;
    double maxStress = 0.0;
    // Per body: min det F, -max det F, max |sigma| (one MPI_MAX reduction).
    std::vector<double> bodyExtremes(nb * 3, -std::numeric_limits<double>::infinity());
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const std::size_t b = static_cast<std::size_t>(set.bodies()[p]);
            const double V = set.volume()[p];
            sums[b * kSums + 0].add(V);
            for (int a = 0; a < 3; ++a) {
                sums[b * kSums + 1 + static_cast<std::size_t>(a)].add(V * (set.x(a)[p] - set.wrapShift(a)[p]));
                sums[b * kSums + 4 + static_cast<std::size_t>(a)].add(V * set.vPrev(a)[p]);
            }
            ++bodyCounts[b];
            Eigen::Matrix3d F;
            for (int r = 0; r < 3; ++r) {
                for (int c = 0; c < 3; ++c) {
                    F(r, c) = set.defGrad(ParticleSet::defGradIndex(r, c))[p];
                }
            }
            const double det = F.determinant();
            detF.push_back(det);
            double s2 = 0.0;
            for (int c = 0; c < ParticleSet::kStressComponents; ++c) {
                const double s = set.sigma(c)[p];
                s2 += (c < 3 ? 1.0 : 2.0) * s * s;
            }
            maxStress = std::max(maxStress, std::sqrt(s2));
            bodyExtremes[b * 3 + 0] = std::max(bodyExtremes[b * 3 + 0], -det);
            bodyExtremes[b * 3 + 1] = std::max(bodyExtremes[b * 3 + 1], det);
            bodyExtremes[b * 3 + 2] = std::max(bodyExtremes[b * 3 + 2], std::sqrt(s2));
        }
    }
    MPI_Allreduce(MPI_IN_PLACE, bodyExtremes.data(), static_cast<int>(bodyExtremes.size()), MPI_DOUBLE, MPI_MAX,
                  m_comm.raw());
    MPI_Allreduce(MPI_IN_PLACE, bodyCounts.data(), static_cast<int>(bodyCounts.size()), MPI_LONG_LONG, MPI_SUM,
                  m_comm.raw());
    const std::vector<double> global = m_comm.sumExactly(sums);
    evaluateContact();
    for (std::size_t b = 0; b < nb; ++b) {
        SolidBodyDiagnostics d;
        d.wallGap = m_contact.wallGaps()[b];
        d.bodyGap = m_contact.bodyGaps()[b];
        d.contactForce = m_contact.forces()[b];
        d.particleVolume = global[b * kSums];
        d.particles = bodyCounts[b];
        if (d.particleVolume > 0.0) {
            d.centroid = Vec3(global[b * kSums + 1], global[b * kSums + 2], global[b * kSums + 3]) / d.particleVolume;
            d.meanVelocity = Vec3(global[b * kSums + 4], global[b * kSums + 5], global[b * kSums + 6]) / d.particleVolume;
        }
        if (d.particles > 0) {
            d.detFMin = -bodyExtremes[b * 3 + 0];
            d.detFMax = bodyExtremes[b * 3 + 1];
            d.maxStress = bodyExtremes[b * 3 + 2];
        }
        d.clippedMeshVolume = b < m_bodyClippedVolume.size() ? m_comm.sumReproducible(m_bodyClippedVolume[b]) : 0.0;
        out.bodies.push_back(d);
    }
    // Mesh volumes.
    const CubeLayout& L = m_state.layout();
    const Real cell = std::pow(m_state.grid().dx(), m_dim);
    // Per-cube partial sums added exactly: independent of the partition.
    const auto numCubes = static_cast<std::size_t>(m_state.partition().numMyCubes());
    std::vector<double> meshPerCube(numCubes, 0.0), clippedPerCube(numCubes, 0.0);
    double solid = 0.0, overfull = 0.0; // whole numbers: exact in any order
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView phi = m_state.volumeFraction.view(cube);
        double mesh = 0.0, clipped = 0.0;
        forEachCell(L, [&](int i, int j, int k) {
            const double f = phi(i, j, k);
            mesh += f * cell;
            clipped += std::min(f, 1.0) * cell;
            if (f > 0.5) {
                solid += 1.0;
                overfull += f > 1.05 ? 1.0 : 0.0;
            }
        });
        meshPerCube[static_cast<std::size_t>(cube)] = mesh;
        clippedPerCube[static_cast<std::size_t>(cube)] = clipped;
    }
    out.meshVolume = m_comm.sumReproducible(meshPerCube);
    out.clippedMeshVolume = m_comm.sumReproducible(clippedPerCube);
    const double solidCells = m_comm.sum(solid);
    out.overfullFraction = solidCells > 0.0 ? m_comm.sum(overfull) / solidCells : 0.0;
    out.maxStress = m_comm.max(maxStress);
    // det F percentiles over all particles (gathered: diagnostics are occasional).
    std::vector<double> all = m_comm.allGatherv(detF);
    if (!all.empty()) {
        std::sort(all.begin(), all.end());
        out.detFMin = all.front();
        out.detFMax = all.back();
        out.detFP01 = all[static_cast<std::size_t>(0.01 * static_cast<double>(all.size() - 1))];
        out.detFP99 = all[static_cast<std::size_t>(0.99 * static_cast<double>(all.size() - 1))];
        out.detFOutside = std::count_if(all.begin(), all.end(), [](double v) { return v < 0.5 || v > 2.0; });
        // (det F)^2 - 1 increases with det F >= 0: its percentiles are those of det F.
        const auto detBMinus1 = [&](double q) {
            const double detF = all[static_cast<std::size_t>(q * static_cast<double>(all.size() - 1))];
            return detF * detF - 1.0;
        };
        out.detBMinus1P01 = detBMinus1(0.01);
        out.detBMinus1P50 = detBMinus1(0.5);
        out.detBMinus1P99 = detBMinus1(0.99);
    }

    return out;
}

} // namespace cubefsi
