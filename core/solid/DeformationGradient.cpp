#include "core/solid/DeformationGradient.hpp"

#include "cube/CellLoops.hpp"
#include "cube/Field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cubefsi {

DeformationGradient::DeformationGradient(int bodies, EdgeDifferences edgeDifferences,
                                         SimulationState& state, const CubeLayout& layout,
                                         HaloExchanger& halo, BoundaryFill& boundary,
                                         const ParticleTransfer& transfer)
    : m_state(state), m_halo(halo), m_boundary(boundary), m_transfer(transfer),
      m_dim(state.dimension()), m_bodies(bodies),
      m_centralOnly(edgeDifferences == EdgeDifferences::Extend),
      m_weight("solid_weight", layout, state.partition().numMyCubes(), 1),
      m_moments("solid_moments", layout, state.partition().numMyCubes(), 2 * state.dimension()),
      m_owner("solid_owner", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyWeight("body_weight", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyMoments("body_moments", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0,
                    2 * state.dimension()),
      m_mask("solid_mask", layout, state.partition().numMyCubes(), 1),
      m_defGrad("deformation_gradient", layout, state.partition().numMyCubes(),
                state.dimension() * state.dimension()) {}

void DeformationGradient::differentiate(Field& scratch) {
    differenceCells(scratch); // F^-1 = M_X M_x^-1 at valid cells
    extend(scratch);          // two cells beyond the valid set
}

void DeformationGradient::depositBodies(BodySelection select, Field& weight, Field& moments) {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    ParticleColumns columns(particles);
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    for (int c = 0; c < 2 * d; ++c) {
        columns.addValues(m_displacement, c);
    }
    m_transfer.depositToCells(particles, columns, weight, moments, select);
    // sum w V x_local - x_c sum w V = sum w V (x_p - x_c), in the depositing
    // cube's frame, for every cell it wrote (interior and ghost layer 1).
    const int kRing = d == 3 ? 1 : 0;
    const int ringLo[3] = {-1, -1, -kRing};
    const int ringHi[3] = {L.n + 1, L.n + 1, L.nz() + kRing};
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView w = weight.cview(cube.local);
        for (int a = 0; a < d; ++a) {
            const FieldView m = moments.view(cube.local, d + a);
            forEachCellInBox(ringLo, ringHi, [&](int i, int j, int k) {
                const int idx[3] = {i, j, k};
                m(i, j, k) -= (idx[a] + 0.5) * h * w(i, j, k);
            });
        }
    });
    // Deposits beyond walls belong to no particle average: accumulate drops them.
    m_halo.accumulate({&weight, &moments});
}

void DeformationGradient::keepHeaviestBody(const BodyGroups& groups, int group,
                                           const Field& groupWeight, const Field& groupMoments) {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int ncomp = m_moments.numComponents();
    const auto stride = static_cast<std::ptrdiff_t>(m_moments.layout().blockSize());
    const std::span<const int> members = groups.members(group);
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const Vec3& lo = cube.lo;
        const ConstFieldView wb = groupWeight.view(cube.local);
        const FieldView w = m_weight.view(cube.local);
        const ConstFieldView from = groupMoments.view(cube.local, 0);
        const FieldView to = m_moments.view(cube.local, 0);
        const FieldView owner = m_owner.view(cube.local);
        int body = members.front();
        forEachCell(L, [&](int i, int j, int k) {
            if (wb(i, j, k) <= 0.0 || wb(i, j, k) < w(i, j, k)) {
                return;
            }
            if (members.size() > 1) {
                const Vec3 centre = lo + Vec3(i + 0.5, j + 0.5, k + 0.5) * h;
                body = groups.depositingBody(group, centre, body);
            }
            // On a tie the lower body index keeps the cell.
            if (wb(i, j, k) == w(i, j, k) && body > owner(i, j, k)) {
                return;
            }
            w(i, j, k) = wb(i, j, k);
            owner(i, j, k) = body;
            for (int c = 0; c < ncomp; ++c) {
                (&to(i, j, k))[c * stride] = (&from(i, j, k))[c * stride];
            }
        });
    });
}

void DeformationGradient::referenceMapToCells(const BodyGroups& groups) {
    ParticleContainer& particles = m_state.particles;
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    // Per particle: the displacement x - (X + wrapShift) and x in the frame
    // of its cube (so that offsets from cell centres are frame-free sums).
    m_displacement.resize(particles, 2 * d);
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const Vec3 origin = m_state.grid().cubeLo(particles.cube(l));
        for (int a = 0; a < d; ++a) {
            const std::span<const Real> x = set.x(a);
            const std::span<const Real> X = set.refMap(a);
            const std::span<const Real> shift = set.wrapShift(a);
            const std::span<Real> disp = m_displacement.values(l, a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                disp[p] = x[p] - (X[p] + shift[p]);
            }
            const std::span<Real> local = m_displacement.values(l, d + a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                local[p] = x[p] - origin[a];
            }
        }
    }
    if (m_bodies == 1) {
        depositBodies(kAllBodies, m_weight, m_moments);
    } else {
        // Bodies do not mix their reference maps: a cell takes the moments of
        // the body with the largest weight in it (the lowest index on a tie).
        m_owner.fill(0.0);
        m_weight.fill(0.0);
        m_moments.fill(0.0);
        for (int g = 0; g < groups.numGroups(); ++g) {
            depositBodies(BodySelection(groups.groupOfBody(), g), m_bodyWeight, m_bodyMoments);
            keepHeaviestBody(groups, g, m_bodyWeight, m_bodyMoments);
        }
    }
    // Means per cell and the valid cells, ghosts included.
    const Real fullCell = std::pow(h, d);
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView w = m_weight.cview(cube.local);
        const FieldView valid = m_mask.view(cube.local);
        for (int c = 0; c < 2 * d; ++c) {
            const FieldView m = m_moments.view(cube.local, c);
            forEachCell(L, [&](int i, int j, int k) {
                m(i, j, k) = w(i, j, k) > 0.0 ? m(i, j, k) / w(i, j, k) : 0.0;
                if (c == 0) {
                    valid(i, j, k) = w(i, j, k) >= 0.5 * fullCell ? 1.0 : 0.0;
                }
            });
        }
    });
    if (m_bodies > 1) {
        m_halo.exchange({&m_moments, &m_mask, &m_owner});
    } else {
        m_halo.exchange({&m_moments, &m_mask});
    }
    m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
}

namespace {

// Determinant of the leading d x d block in closed form (a dynamic-size
// block's determinant() runs a heap-allocating LU per cell).
double leadingDeterminant(const Eigen::Matrix3d& m, int d) {
    return d == 3 ? m.determinant() : m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0);
}

} // namespace

void DeformationGradient::differenceCells(Field& nextMask) {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView mask = m_mask.cview(cube.local);
        // One body: every valid cell holds its map (no owner field).
        const bool severalBodies = m_bodies > 1;
        const ConstFieldView owner = severalBodies ? m_owner.cview(cube.local) : ConstFieldView{};
        const FieldView next = nextMask.view(cube.local);
        ConstFieldView disp[3];
        ConstFieldView offset[3];
        FieldView F[9];
        for (int a = 0; a < d; ++a) {
            disp[a] = m_moments.cview(cube.local, a);
            offset[a] = m_moments.cview(cube.local, d + a);
        }
        for (int c = 0; c < m_dim * m_dim; ++c) {
            F[c] = m_defGrad.view(cube.local, c);
        }
        forEachCell(L, [&](int i, int j, int k) {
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
                if (m_centralOnly ? !(plus && minus) : !(plus || minus)) {
                    ok = false;
                    break;
                }
                // Central where both neighbours are valid, else one-sided
                // (edge_differences: one_sided).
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
                const double det = leadingDeterminant(MX, d);
                ok = std::abs(det) > 1e-12 * std::pow(h, d);
                if (ok) {
                    cellF = Mx * MX.inverse();
                    // The mixture is incompressible: a volume change
                    // this large is a failed reconstruction, not a strain.
                    const double J = leadingDeterminant(cellF, d);
                    ok = J > 1.0 / kMaxCellVolumeChange && J < kMaxCellVolumeChange;
                }
            }
            next(i, j, k) = ok ? 1.0 : 0.0;
            for (int r = 0; r < d; ++r) {
                for (int c = 0; c < d; ++c) {
                    F[r * d + c](i, j, k) = ok ? cellF(r, c) : 0.0;
                }
            }
        });
    });
    std::swap(m_mask.data(), nextMask.data());
}

void DeformationGradient::extend(Field& scratch) {
    const CubeLayout& L = m_state.layout();
    const int d = m_dim;
    std::vector<unsigned char> rowKnown;
    for (int pass = 0; pass < 2; ++pass) {
        m_halo.exchange({&m_defGrad, &m_mask});
        m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
        forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
            const ConstFieldView mask = m_mask.cview(cube.local);
            const FieldView next = scratch.view(cube.local);
            FieldView F[9];
            for (int c = 0; c < m_dim * m_dim; ++c) {
                F[c] = m_defGrad.view(cube.local, c);
            }
            const int kr = d == 3 ? 1 : 0;
            // Rows (fixed j, k, ghosts included) holding a known cell: most
            // of the mesh is fluid, and a row whose neighbour rows hold none
            // is copied without looking at 3^d neighbours per cell.
            const int rows = L.n + 2;
            rowKnown.assign(static_cast<std::size_t>(rows * (d == 3 ? rows : 1)), 0);
            for (int k = -kr; k < L.nz() + kr; ++k) {
                for (int j = -1; j <= L.n; ++j) {
                    bool any = false;
                    for (int i = -1; i <= L.n && !any; ++i) {
                        any = mask(i, j, k) > 0.5;
                    }
                    rowKnown[static_cast<std::size_t>((j + 1) + rows * (k + kr))] = any ? 1 : 0;
                }
            }
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    bool nearKnown = false;
                    for (int dk = -kr; dk <= kr; ++dk) {
                        for (int dj = -1; dj <= 1; ++dj) {
                            nearKnown = nearKnown || rowKnown[static_cast<std::size_t>(
                                                         (j + dj + 1) + rows * (k + dk + kr))] != 0;
                        }
                    }
                    for (int i = 0; i < L.n; ++i) {
                        next(i, j, k) = mask(i, j, k);
                        if (!nearKnown || mask(i, j, k) > 0.5) {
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
                                        for (int c = 0; c < m_dim * m_dim; ++c) {
                                            sum[c] += F[c](i + di, j + dj, k + dk);
                                        }
                                    }
                                }
                            }
                        }
                        if (count > 0) {
                            next(i, j, k) = 2.0; // extended in this pass
                            for (int c = 0; c < m_dim * m_dim; ++c) {
                                F[c](i, j, k) = sum[c] / count;
                            }
                        }
                    }
                }
            }
        });
        std::swap(m_mask.data(), scratch.data());
    }
    m_halo.exchange({&m_defGrad, &m_mask});
    m_boundary.fillScalar(m_mask, ScalarBoundary::Zero);
}

void DeformationGradient::referenceMapAtCells(Field& out) const {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    forEachOwnedCube(m_state.grid(), m_state.partition(), [&](const OwnedCube& cube) {
        const Vec3& lo = cube.lo;
        const ConstFieldView w = m_weight.view(cube.local);
        for (int a = 0; a < m_dim; ++a) {
            const ConstFieldView disp = m_moments.view(cube.local, a);
            const ConstFieldView offset = m_moments.view(cube.local, m_dim + a);
            const FieldView X = out.view(cube.local, a);
            forEachCell(L, [&](int i, int j, int k) {
                const int idx[3] = {i, j, k};
                const Real centre = lo[a] + (idx[a] + 0.5) * h;
                X(i, j, k) = w(i, j, k) > 0.0 ? centre + offset(i, j, k) - disp(i, j, k) : 0.0;
            });
        }
    });
}

} // namespace cubefsi
