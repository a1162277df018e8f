#include "core/solid/SolidToMesh.hpp"

#include "cube/CellLoops.hpp"

#include <algorithm>
#include <array>
#include <cmath>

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
int cubesFor(StressTransfer user, StressTransfer used, const SimulationState& state) {
    return user == used ? state.partition().numMyCubes() : 0;
}

} // namespace

SolidToMesh::SolidToMesh(const SolidModelConfig& model, const FluidConfig& fluid, bool contact,
                         SimulationState& state, HaloExchanger& halo, BoundaryFill& boundary,
                         SolidWorkspace& work, const std::vector<Material>& materials)
    : m_stressTransfer(model.stressTransfer), m_fluidDensity(fluid.density),
      m_fluidViscosity(fluid.viscosity), m_contact(contact), m_state(state), m_halo(halo),
      m_boundary(boundary), m_work(work), m_materials(materials), m_dim(state.dimension()),
      // Only the face transfer needs these (4 components in 3D).
      m_faceWeight("face_weight", work.layout,
                   cubesFor(StressTransfer::Faces, model.stressTransfer, state), 1),
      m_faceValues("face_values", work.layout,
                   cubesFor(StressTransfer::Faces, model.stressTransfer, state), state.dimension()),
      // Only the cell transfer needs it (6 components in 3D).
      m_cellStress("cell_stress", work.layout,
                   cubesFor(StressTransfer::Cells, model.stressTransfer, state),
                   state.dimension() * (state.dimension() + 1) / 2) {
    if (contact) {
        m_state.bodyForce =
            Field("body_force", state.layout(), state.partition().numMyCubes(), state.dimension());
    }
}

void SolidToMesh::write(const std::vector<Vec3>& contactPerVolume) {
    if (m_stressTransfer == StressTransfer::Cells) {
        cellStressToFaces(); // sigma_c = (sum w sigma / sum w) min(phi_c, 1); faces: mean of two
                             // cells
    } else {
        faceStress(); // sigma_f = (sum w sigma / sum w) min(phi_f, 1)
    }
    volumeFractionAndMixture(contactPerVolume); // phi, rho, mu (ghosts valid)
}

void SolidToMesh::faceStress() {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    const Real fullCell = std::pow(m_state.grid().dx(), d);
    for (int a = 0; a < d; ++a) {
        ParticleColumns columns(particles);
        for (int m = 0; m < d; ++m) {
            columns.addStress(stressIndex(a, m));
        }
        m_work.transfer.depositToFaces(a, particles, columns, m_faceWeight, m_faceValues);
        m_work.transfer.completeDeposit(m_work.halo,
                                        DepositFields{&m_faceWeight, &m_faceValues, a});
        const Axis e(a);
        forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
            const bool lowWall = cube.isBoundaryFace(2 * a);
            const bool highWall = cube.isBoundaryFace(2 * a + 1);
            const ConstFieldView w = m_faceWeight.cview(cube.local);
            // Faces 0..n along a (face n: the high wall's, or filled from the
            // neighbour by the exchange below).
            for (int m = 0; m < d; ++m) {
                const ConstFieldView q = m_faceValues.cview(cube.local, m);
                const FieldView out = m_state.solidStress.view(cube.local, a * d + m);
                forEachFace(L, a, [&](int i, int j, int k) {
                    const int along = e.di * i + e.dj * j + e.dk * k;
                    // A wall face has half a control volume in the domain.
                    const bool wallFace = (along == 0 && lowWall) || (along == L.n && highWall);
                    out(i, j, k) = normalisedInSolid(q(i, j, k), w(i, j, k),
                                                     wallFace ? 0.5 * fullCell : fullCell);
                });
            }
        });
    }
    m_halo.exchange(m_state.solidStress);
}

void SolidToMesh::cellStressToFaces() {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    const Real fullCell = std::pow(m_state.grid().dx(), d);
    Field& weight = m_work.cellScratch;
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
    m_work.transfer.depositToCells(particles, columns, weight, m_cellStress);
    m_work.transfer.completeDeposit(m_work.halo,
                                    DepositFields{&weight, &m_cellStress, kCellCentred});
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView w = weight.cview(cube.local);
        for (int c = 0; c < unique; ++c) {
            const FieldView q = m_cellStress.view(cube.local, c);
            forEachCell(L, [&](int i, int j, int k) {
                q(i, j, k) = normalisedInSolid(q(i, j, k), w(i, j, k), fullCell);
            });
        }
    });
    // Beyond a wall the stress mirrors evenly: a wall face carries the stress
    // of the cell next to it (the deposits there were folded back already).
    m_work.halo.exchange(m_cellStress);
    m_boundary.fillScalar(m_cellStress, ScalarBoundary::ZeroGradient, 1);
    // Face value = mean of the two cells: the compact divergence of it is the
    // central divergence of the cell stress, the adjoint of the central
    // differences that give F.
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        for (int a = 0; a < d; ++a) {
            const Axis e(a);
            for (int m = 0; m < d; ++m) {
                const ConstFieldView q = m_cellStress.cview(cube.local, slot[a][m]);
                const FieldView out = m_state.solidStress.view(cube.local, a * d + m);
                forEachFace(L, a, [&](int i, int j, int k) {
                    out(i, j, k) = 0.5 * (q(i, j, k) + q(i - e.di, j - e.dj, k - e.dk));
                });
            }
        }
    });
    // No exchange: every face a cube's momentum balance reads (its own faces
    // 0..n along each axis) was just computed from valid cell ghosts.
}

void SolidToMesh::volumeFractionAndMixture(const std::vector<Vec3>& contactPerVolume) {
    const CubeLayout& L = m_state.layout();
    const Real fullCell = std::pow(m_state.grid().dx(), m_dim);
    const double rhoF = m_fluidDensity;
    const double muF = m_fluidViscosity;
    const int forceComponents = m_contact ? m_dim : 0;
    m_state.volumeFraction.fill(0.0);
    m_state.density.fill(0.0);   // sum_b phi_b rho_b, then the mixture
    m_state.viscosity.fill(0.0); // sum_b phi_b mu_b, then the mixture
    if (m_contact) {
        m_state.bodyForce.fill(0.0); // each body adds its share
    }
    const auto numCubes = static_cast<std::size_t>(m_state.partition().numMyCubes());
    m_bodyClippedVolume.assign(m_materials.size(), std::vector<double>(numCubes, 0.0));
    const bool severalBodies = m_work.severalBodies();
    const BodyGroups& groups = m_work.groups;
    const Real h = m_state.grid().dx();
    const int numGroups = severalBodies ? groups.numGroups() : 1;
    Field& weight = m_work.cellScratch;
    for (int g = 0; g < numGroups; ++g) {
        m_work.depositVolume(m_state.particles,
                             severalBodies ? BodySelection(groups.groupOfBody(), g)
                                           : BodySelection(kAllBodies),
                             weight);
        forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
            const ConstFieldView w = weight.cview(cube.local);
            const FieldView phi = m_state.volumeFraction.view(cube.local);
            const FieldView rho = m_state.density.view(cube.local);
            const FieldView mu = m_state.viscosity.view(cube.local);
            FieldView force[3];
            for (int a = 0; a < forceComponents; ++a) {
                force[a] = m_state.bodyForce.view(cube.local, a);
            }
            int body = severalBodies ? groups.members(g).front() : 0;
            forEachCell(L, [&](int i, int j, int k) {
                if (w(i, j, k) <= 0.0) {
                    return;
                }
                if (severalBodies) {
                    body = groups.depositingBody(g, cube.lo + Vec3(i + 0.5, j + 0.5, k + 0.5) * h,
                                                 body);
                }
                const auto b = static_cast<std::size_t>(body);
                const Material& mat = m_materials[b];
                const Real phiB = w(i, j, k) / fullCell;
                phi(i, j, k) += phiB;
                rho(i, j, k) += phiB * mat.density;
                mu(i, j, k) += phiB * mat.viscosity;
                m_bodyClippedVolume[b][static_cast<std::size_t>(cube.local)] +=
                    std::min(phiB, 1.0) * fullCell;
                // The body's contact force with the shape of its excess
                // weight (rho - rho_f = phi_b (rho_b - rho_f)): a body held
                // up by it is in hydrostatic balance cell by cell.
                for (int a = 0; a < forceComponents; ++a) {
                    force[a](i, j, k) += contactPerVolume[b][a] * w(i, j, k) / fullCell;
                }
            });
        });
    }
    // Mixture with the solid fraction clipped at 1 (an over-full cell is solid).
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView phi = m_state.volumeFraction.cview(cube.local);
        const FieldView rho = m_state.density.view(cube.local);
        const FieldView mu = m_state.viscosity.view(cube.local);
        forEachCell(L, [&](int i, int j, int k) {
            const Real total = phi(i, j, k);
            const Real scale = total > 1.0 ? 1.0 / total : 1.0;
            rho(i, j, k) = (1.0 - total * scale) * rhoF + scale * rho(i, j, k);
            mu(i, j, k) = (1.0 - total * scale) * muF + scale * mu(i, j, k);
        });
    });
    std::vector<Field*> mixture{&m_state.volumeFraction, &m_state.density, &m_state.viscosity};
    if (m_contact) {
        mixture.push_back(&m_state.bodyForce);
    }
    m_halo.exchange(mixture);
    for (Field* f : mixture) {
        m_boundary.fillScalar(*f, ScalarBoundary::ZeroGradient);
    }
}

void SolidToMesh::imposeBodyVelocities(const std::vector<std::array<double, 3>>& bodyVelocity,
                                       Field& velocity) {
    const CubeLayout& L = m_state.layout();
    const Real fullCell = std::pow(m_state.grid().dx(), m_dim);
    const double rhoF = m_fluidDensity;
    // The momentum of the mixture, rho u = (1 - phi) rho_f u_f + sum_b phi_b
    // rho_b u_b (phi clipped at 1 as in rho), over its density rho: the
    // mixture velocity is the mass-averaged one.
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView phi = m_state.volumeFraction.cview(cube.local);
        const ConstFieldView rho = m_state.density.cview(cube.local);
        for (int a = 0; a < m_dim; ++a) {
            const FieldView u = velocity.view(cube.local, a);
            forEachCell(L, [&](int i, int j, int k) {
                u(i, j, k) *= (1.0 - std::min(phi(i, j, k), 1.0)) * rhoF / rho(i, j, k);
            });
        }
    });
    Field& weight = m_work.cellScratch;
    for (std::size_t b = 0; b < bodyVelocity.size(); ++b) {
        const std::array<double, 3>& ub = bodyVelocity[b];
        if (ub == std::array<double, 3>{0.0, 0.0, 0.0}) {
            continue;
        }
        m_work.depositVolume(m_state.particles, static_cast<int>(b), weight);
        const double rhoB = m_materials[b].density;
        forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
            const ConstFieldView w = weight.cview(cube.local);
            const ConstFieldView phi = m_state.volumeFraction.cview(cube.local);
            const ConstFieldView rho = m_state.density.cview(cube.local);
            for (int a = 0; a < m_dim; ++a) {
                const FieldView u = velocity.view(cube.local, a);
                forEachCell(L, [&](int i, int j, int k) {
                    const Real total = phi(i, j, k);
                    const Real scale = total > 1.0 ? 1.0 / total : 1.0;
                    const Real phiB = scale * w(i, j, k) / fullCell;
                    u(i, j, k) += phiB * rhoB / rho(i, j, k) * ub[static_cast<std::size_t>(a)];
                });
            }
        });
    }
}

} // namespace cubefsi
