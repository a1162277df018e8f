#include "core/DeformationGradient.hpp"

#include "cube/Field.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace cubefsi {

namespace {

// The local linear fit D ~ D_c + grad D (x - x_c) of one cell from its fit
// moments (FitMomentLayout{dim, dim}, components `stride` apart), and its
// support in [0, 1], a smooth function of the moments: 0 where the particles
// are too few or too flat to fit a gradient.
struct CellFit {
    Real support = 0.0;
    Eigen::Matrix3d gradD = Eigen::Matrix3d::Zero(); // dD_a / dx_b
    Vec3 centreD = Vec3::Zero();                     // D at the cell centre
    Vec3 meanOffset = Vec3::Zero();                  // weighted mean of x_p - x_c
    Vec3 meanD = Vec3::Zero();                       // weighted mean of D_p
};

Real smoothStep(Real t) {
    t = t > 0.0 ? (t < 1.0 ? t : 1.0) : 0.0;
    return t * t * (3.0 - 2.0 * t);
}

CellFit fitCell(const Real* m, std::ptrdiff_t stride, int d, Real h, Real fullCell) {
    const FitMomentLayout fit{d, d};
    CellFit out;
    const Real W = m[fit.weight() * stride];
    if (!(W > 0.0)) {
        return out;
    }
    // Moments about the weighted mean offset: the covariance of r (in cells)
    // and of (D, r). Particles filling the stencil give ~1/4 per axis (the
    // B-spline's variance).
    Eigen::Vector3d rBar = Eigen::Vector3d::Zero();
    Eigen::Matrix3d C = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
    for (int a = 0; a < d; ++a) {
        rBar(a) = m[fit.offset(a) * stride] / W;
        out.meanD(a) = m[fit.column(a) * stride] / W;
    }
    for (int a = 0; a < d; ++a) {
        for (int b = 0; b < d; ++b) {
            C(a, b) = m[fit.second(a, b) * stride] / W - rBar(a) * rBar(b);
            G(a, b) = m[fit.columnOffset(a, b) * stride] / W - out.meanD(a) * rBar(b);
        }
    }
    out.meanOffset = h * Vec3(rBar(0), rBar(1), rBar(2));
    // Full support from half a cell of particles with a well-spread sample;
    // none below a quarter of a cell or a twentieth of the full spread's
    // determinant.
    const Real spread = C.determinant() / std::pow(0.25, d);
    out.support = smoothStep((W / fullCell - 0.25) / 0.25) * smoothStep((spread - 0.05) / 0.1);
    if (!(out.support > 0.0)) {
        out.support = 0.0;
        return out;
    }
    const Eigen::Matrix3d slope = G * C.inverse(); // dD / dr, r in cells
    out.gradD = slope / h;
    for (int a = 0; a < d; ++a) {
        out.centreD(a) = out.meanD(a) - slope.row(a).dot(rBar);
    }
    return out;
}

} // namespace

DeformationGradient::DeformationGradient(const CaseConfig& config, SimulationState& state,
                                         const CubeLayout& layout, HaloExchanger& halo,
                                         BoundaryFill& boundary, const ParticleTransfer& transfer)
    : m_method(config.deformationGradient), m_state(state), m_halo(halo), m_boundary(boundary),
      m_transfer(transfer), m_dim(state.dimension()),
      m_bodies(static_cast<int>(config.solids.size())),
      m_weight("solid_weight", layout,
               m_method == DeformationGradientMethod::Difference ? state.partition().numMyCubes()
                                                                 : 0,
               1),
      m_moments("solid_moments", layout, state.partition().numMyCubes(), momentComponents()),
      m_owner("solid_owner", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0, 1),
      m_bodyWeight("body_weight", layout,
                   m_bodies > 1 && m_method == DeformationGradientMethod::Difference
                       ? state.partition().numMyCubes()
                       : 0,
                   1),
      m_bodyMoments("body_moments", layout, m_bodies > 1 ? state.partition().numMyCubes() : 0,
                    momentComponents()),
      m_support("solid_support", layout, state.partition().numMyCubes(), 1),
      m_defGrad("deformation_gradient", layout, state.partition().numMyCubes(),
                state.dimension() * state.dimension()) {}

int DeformationGradient::momentComponents() const {
    return m_method == DeformationGradientMethod::Fit ? FitMomentLayout{m_dim, m_dim}.size()
                                                      : 2 * m_dim;
}

void DeformationGradient::rebuild(Field& scratch) {
    depositDisplacements(); // moments per cell (the heaviest body's)
    if (m_method == DeformationGradientMethod::Fit) {
        fitCells();
    } else {
        differenceCells(scratch);
    }
    extend(scratch);
}

void DeformationGradient::depositBody(int body, Field& weight, Field& moments) {
    ParticleContainer& particles = m_state.particles;
    const int d = m_dim;
    ParticleColumns columns(particles);
    if (m_method == DeformationGradientMethod::Fit) {
        for (int a = 0; a < d; ++a) {
            columns.addValues(m_displacement, a);
        }
        m_transfer.depositFitMoments(particles, columns, moments, body);
        // The offsets are frame-free; beyond walls accumulate drops them.
        m_halo.accumulate({&moments});
        return;
    }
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
    const bool fit = m_method == DeformationGradientMethod::Fit;
    const int ncomp = m_moments.numComponents();
    const auto stride = static_cast<std::ptrdiff_t>(m_moments.layout().blockSize());
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        // The fit's weight is its moment 0.
        const ConstFieldView wb = fit ? bodyMoments.view(cube, 0) : bodyWeight.view(cube);
        const FieldView w = fit ? m_moments.view(cube, 0) : m_weight.view(cube);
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
    const bool fit = m_method == DeformationGradientMethod::Fit;
    // Per particle: the displacement x - (X + wrapShift) and, for the
    // difference scheme, x in the frame of its cube (so that offsets from cell
    // centres are frame-free sums).
    m_displacement.resize(particles, fit ? d : 2 * d);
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
            if (!fit) {
                const std::span<Real> local = m_displacement.values(l, d + a);
                for (std::size_t p = 0; p < x.size(); ++p) {
                    local[p] = x[p] - origin[a];
                }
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
    if (fit) {
        return; // fitCells() works from the moments alone, cell by cell
    }
    // Difference scheme: means per cell and the valid cells, ghosts included.
    const Real fullCell = std::pow(h, d);
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView w = static_cast<const Field&>(m_weight).view(cube);
        const FieldView valid = m_support.view(cube);
        for (int c = 0; c < 2 * d; ++c) {
            const FieldView m = m_moments.view(cube, c);
            for (int k = 0; k < L.nz(); ++k) {
                for (int j = 0; j < L.n; ++j) {
                    for (int i = 0; i < L.n; ++i) {
                        m(i, j, k) = w(i, j, k) > 0.0 ? m(i, j, k) / w(i, j, k) : 0.0;
                        if (c == 0) {
                            valid(i, j, k) = w(i, j, k) >= 0.5 * fullCell ? 1.0 : 0.0;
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
                            const Real dOffset =
                                offset[a](i + ip * e.di, j + ip * e.dj, k + ip * e.dk) -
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
    std::swap(m_support.data(), nextSupport.data());
}

void DeformationGradient::fitCells() {
    const CubeLayout& L = m_state.layout();
    const Real h = m_state.grid().dx();
    const Real fullCell = std::pow(h, m_dim);
    const int d = m_dim;
    const auto stride = static_cast<std::ptrdiff_t>(m_moments.layout().blockSize());
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const ConstFieldView moments = static_cast<const Field&>(m_moments).view(cube, 0);
        const FieldView support = m_support.view(cube);
        FieldView F[9];
        for (int c = 0; c < d * d; ++c) {
            F[c] = m_defGrad.view(cube, c);
        }
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const CellFit fit = fitCell(&moments(i, j, k), stride, d, h, fullCell);
                    Real s = fit.support;
                    Eigen::Matrix3d cellF = Eigen::Matrix3d::Zero();
                    if (s > 0.0) {
                        // X = x - D: F^-1 = dX/dx = I - grad D.
                        const Eigen::Matrix3d inverseF = Eigen::Matrix3d::Identity() - fit.gradD;
                        if (std::abs(inverseF.determinant()) > 1e-12) {
                            cellF = inverseF.inverse();
                        } else {
                            s = 0.0;
                        }
                    }
                    support(i, j, k) = s;
                    for (int r = 0; r < d; ++r) {
                        for (int c = 0; c < d; ++c) {
                            F[r * d + c](i, j, k) = s > 0.0 ? cellF(r, c) : 0.0;
                        }
                    }
                }
            }
        }
    }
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
    const Real fullCell = std::pow(h, m_dim);
    const bool fit = m_method == DeformationGradientMethod::Fit;
    const auto stride = static_cast<std::ptrdiff_t>(m_moments.layout().blockSize());
    for (int cube = 0; cube < m_state.partition().numMyCubes(); ++cube) {
        const Vec3 lo =
            m_state.grid().cubeLo(m_state.partition().myCubes()[static_cast<std::size_t>(cube)]);
        const ConstFieldView moments = m_moments.view(cube, 0);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    const int idx[3] = {i, j, k};
                    CellFit cell;
                    bool any = false;
                    if (fit) {
                        cell = fitCell(&moments(i, j, k), stride, m_dim, h, fullCell);
                        any = moments(i, j, k) > 0.0;
                    } else {
                        any = m_weight.view(cube)(i, j, k) > 0.0;
                        for (int a = 0; a < m_dim; ++a) {
                            cell.meanD(a) = m_moments.view(cube, a)(i, j, k);
                            cell.meanOffset(a) = m_moments.view(cube, m_dim + a)(i, j, k);
                        }
                    }
                    for (int a = 0; a < m_dim; ++a) {
                        const Real centre = lo[a] + (idx[a] + 0.5) * h;
                        const Real X = cell.support > 0.0
                                           ? centre - cell.centreD(a)
                                           : centre + cell.meanOffset(a) - cell.meanD(a);
                        out.view(cube, a)(i, j, k) = any ? X : 0.0;
                    }
                }
            }
        }
    }
}

} // namespace cubefsi
