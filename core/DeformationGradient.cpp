#include "core/DeformationGradient.hpp"

#include "cube/Field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace cubefsi {

namespace {

// The support of a cell from its particle weight W: none below half a cell
// (the prototype's threshold: fewer particles give ill-conditioned F), full
// from kFullSupport, smooth (C^1) in between, so F at the particles changes
// continuously as cells gain or lose particles.
constexpr Real kNoSupport = 0.5;
constexpr Real kFullSupport = 0.7;

Real smoothStep(Real t) {
    t = t > 0.0 ? (t < 1.0 ? t : 1.0) : 0.0;
    return t * t * (3.0 - 2.0 * t);
}

} // namespace

DeformationGradient::DeformationGradient(const CaseConfig& config, SimulationState& state,
                                         const CubeLayout& layout, HaloExchanger& halo,
                                         BoundaryFill& boundary, const ParticleTransfer& transfer)
    : m_state(state), m_halo(halo), m_boundary(boundary), m_transfer(transfer),
      m_dim(state.dimension()), m_bodies(static_cast<int>(config.solids.size())),
      m_weight("solid_weight", layout, state.partition().numMyCubes(), 1),
      m_moments("solid_moments", layout, state.partition().numMyCubes(), 2 * state.dimension()),
      m_owner("solid_owner", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyWeight("body_weight", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyMoments("body_moments", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0,
                    2 * state.dimension()),
      m_support("solid_support", layout, state.partition().numMyCubes(), 1),
      m_defGrad("deformation_gradient", layout, state.partition().numMyCubes(),
                state.dimension() * state.dimension()) {}

void DeformationGradient::rebuild(Field& scratch) {
    depositDisplacements(); // mean D_c and d_c per cell (the heaviest body's), support
    differenceCells(scratch); // F^-1 = M_X M_x^-1 where supported
    extend(scratch);          // two support-weighted passes
}

void DeformationGradient::depositBody(int body, Field& weight, Field& moments) {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    ParticleColumns columns(particles);
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    for (int c = 0; c < 2 * d; ++c) {
        columns.addValues(m_displacement, c);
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
    m_halo.accumulate({&weight, &moments});
}

void DeformationGradient::keepHeaviestBody(int body, const Field& bodyWeight,
                                           const Field& bodyMoments) {
    const CubeLayout& L = m_state.layout();
    const int ncomp = m_moments.numComponents();
    const auto stride = static_cast<std::ptrdiff_t>(m_moments.layout().blockSize());
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView wb = bodyWeight.view(cube);
        const FieldView w = m_weight.view(cube);
        const ConstFieldView from = bodyMoments.view(cube, 0);
        const FieldView to = m_moments.view(cube, 0);
        const FieldView owner = m_owner.view(cube);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    if (wb(i, j, k) <= w(i, j, k)) {
                        continue;
                    }
                    w(i, j, k) = wb(i, j, k);
                    owner(i, j, k) = body;
                    for (int c = 0; c < ncomp; ++c) {
                        (&to(i, j, k))[c * stride] = (&from(i, j, k))[c * stride];
                    }
                }
            }
        }
    }
}

void DeformationGradient::depositDisplacements() {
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
        depositBody(kAllBodies, m_weight, m_moments);
    } else {
        // Bodies do not mix their reference maps: a cell takes the moments of
        // the body with the largest weight in it (the lowest index on a tie).
        m_owner.fill(0.0);
        m_weight.fill(0.0);
        m_moments.fill(0.0);
        for (int b = 0; b < m_bodies; ++b) {
            depositBody(b, m_bodyWeight, m_bodyMoments);
            keepHeaviestBody(b, m_bodyWeight, m_bodyMoments);
        }
    }
    // Means per cell and the support, ghosts included.
    const Real fullCell = std::pow(h, d);
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView w = static_cast<const Field&>(m_weight).view(cube);
        const FieldView support = m_support.view(cube);
        for (int c = 0; c < 2 * d; ++c) {
            const FieldView m = m_moments.view(cube, c);
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        m(i, j, k) = w(i, j, k) > 0.0 ? m(i, j, k) / w(i, j, k) : 0.0;
                        if (c == 0) {
                            support(i, j, k) = smoothStep((w(i, j, k) / fullCell - kNoSupport) /
                                                          (kFullSupport - kNoSupport));
                        }
                    }
                }
            }
        }
    }
    if (m_bodies > 1) {
        m_halo.exchange({&m_moments, &m_support, &m_owner});
    } else {
        m_halo.exchange({&m_moments, &m_support});
    }
    m_boundary.fillScalar(m_support, ScalarBoundary::Zero);
}

void DeformationGradient::differenceCells(Field& nextSupport) {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const int d = m_dim;
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView mask = static_cast<const Field&>(m_support).view(cube);
        // One body: every valid cell holds its map (no owner field).
        const bool severalBodies = m_bodies > 1;
        const ConstFieldView owner =
            severalBodies ? static_cast<const Field&>(m_owner).view(cube) : ConstFieldView{};
        const FieldView next = nextSupport.view(cube);
        ConstFieldView disp[3];
        ConstFieldView offset[3];
        FieldView F[9];
        for (int a = 0; a < d; ++a) {
            disp[a] = static_cast<const Field&>(m_moments).view(cube, a);
            offset[a] = static_cast<const Field&>(m_moments).view(cube, d + a);
        }
        for (int c = 0; c < m_dim * m_dim; ++c) {
            F[c] = m_defGrad.view(cube, c);
        }
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const Real s0 = mask(i, j, k);
                    bool ok = s0 > 0.0;
                    Real support = s0;
                    Eigen::Matrix3d Mx = Eigen::Matrix3d::Identity();
                    Eigen::Matrix3d MD = Eigen::Matrix3d::Zero();
                    auto sameBody = [&](int ii, int jj, int kk) {
                        return !severalBodies || owner(ii, jj, kk) == owner(i, j, k);
                    };
                    for (int b = 0; b < d && ok; ++b) {
                        const Axis e(b);
                        // A neighbour's weight: its support if it holds the
                        // same body's reference map (bodies are not differenced across).
                        Real sp = sameBody(i + e.di, j + e.dj, k + e.dk) ? mask(i + e.di, j + e.dj, k + e.dk) : 0.0;
                        Real sm = sameBody(i - e.di, j - e.dj, k - e.dk) ? mask(i - e.di, j - e.dj, k - e.dk) : 0.0;
                        if (!(sp + sm > 0.0)) {
                            ok = false;
                            break;
                        }
                        support *= std::min(Real(1.0), sp + sm);
                        // The column of the differences: sp (q+ - q0) + sm (q0 - q-),
                        // central for full neighbours, one-sided for one.
                        for (int a = 0; a < d; ++a) {
                            auto column = [&](const ConstFieldView& q) {
                                const Real q0 = q(i, j, k);
                                return sp * (q(i + e.di, j + e.dj, k + e.dk) - q0) +
                                       sm * (q0 - q(i - e.di, j - e.dj, k - e.dk));
                            };
                            Mx(a, b) = (a == b ? (sp + sm) * h : 0.0) + column(offset[a]);
                            MD(a, b) = column(disp[a]);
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
                    next(i, j, k) = ok ? support : 0.0;
                    for (int r = 0; r < d; ++r) {
                        for (int c = 0; c < d; ++c) {
                            F[r * d + c](i, j, k) = ok ? cellF(r, c) : 0.0;
                        }
                    }
                }
            }
        }
    }
    std::swap(m_support.data(), nextSupport.data());
}

void DeformationGradient::extend(Field& scratch) {
    const CubeLayout& L = m_state.layout();
    const int nt = m_dim * m_dim;
    const int kr = m_dim == 3 ? 1 : 0;
    // Values are read from the previous pass only; a pass's new cells wait in
    // m_extension (the interface band, not a field).
    for (int pass = 0; pass < 2; ++pass) {
        m_halo.exchange({&m_defGrad, &m_support});
        m_boundary.fillScalar(m_support, ScalarBoundary::Zero);
        for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
            const ConstFieldView support = static_cast<const Field&>(m_support).view(cube);
            const FieldView next = scratch.view(cube);
            FieldView F[9];
            for (int c = 0; c < nt; ++c) {
                F[c] = m_defGrad.view(cube, c);
            }
            m_extension.clear();
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        const Real s = support(i, j, k);
                        next(i, j, k) = s;
                        if (s >= 1.0) {
                            continue;
                        }
                        Real sum[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
                        Real total = 0.0;
                        for (int dk = -kr; dk <= kr; ++dk) {
                            for (int dj = -1; dj <= 1; ++dj) {
                                for (int di = -1; di <= 1; ++di) {
                                    const Real sn = support(i + di, j + dj, k + dk);
                                    if ((di == 0 && dj == 0 && dk == 0) || !(sn > 0.0)) {
                                        continue;
                                    }
                                    total += sn;
                                    for (int c = 0; c < nt; ++c) {
                                        sum[c] += sn * F[c](i + di, j + dj, k + dk);
                                    }
                                }
                            }
                        }
                        if (!(total > 0.0)) {
                            continue;
                        }
                        next(i, j, k) = std::min(Real(1.0), s + total);
                        m_extension.push_back(
                            static_cast<Real>(&support(i, j, k) - support.origin));
                        for (int c = 0; c < nt; ++c) {
                            m_extension.push_back(s * F[c](i, j, k) + (1.0 - s) * (sum[c] / total));
                        }
                    }
                }
            }
            const auto record = static_cast<std::size_t>(nt) + 1;
            for (std::size_t e = 0; e < m_extension.size(); e += record) {
                const auto offset = static_cast<std::ptrdiff_t>(m_extension[e]);
                for (int c = 0; c < nt; ++c) {
                    F[c].origin[offset] = m_extension[e + 1 + static_cast<std::size_t>(c)];
                }
            }
        }
        std::swap(m_support.data(), scratch.data());
    }
    m_halo.exchange({&m_defGrad, &m_support});
    m_boundary.fillScalar(m_support, ScalarBoundary::Zero);
}

void DeformationGradient::referenceMapAtCells(Field& out) const {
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

} // namespace cubefsi
