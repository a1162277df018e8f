#include "core/solid/BodyContact.hpp"

#include "core/base/ExactSum.hpp"
#include "core/solid/BodyGroups.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace cubefsi {

BodyContact::BodyContact(const std::vector<SolidConfig>& solids, const ContactConfig& contact,
                         const BoundaryConfig& boundary, const SimulationState& state)
    : m_state(state), m_boundaryParticles(solids, state.dimension(), 2.0 * state.grid().dx()),
      m_forcesOn(contact.enabled),
      m_wallForcesOn(contact.enabled && contact.walls == WallContact::Particles),
      m_dim(state.dimension()), m_range(contact.range * state.grid().dx()),
      m_reach((2.0 + contact.range) * state.grid().dx()), m_stiffness(contact.stiffness),
      m_lo(state.grid().lo()), m_hi(state.grid().hi()) {
    const double h = state.grid().dx();
    for (const SolidConfig& s : solids) {
        double spacing = 0.0;
        for (int a = 0; a < m_dim; ++a) {
            spacing += h / s.particlesPerCell[static_cast<std::size_t>(a)];
        }
        m_spacing.push_back(spacing / m_dim);
        m_shear.push_back(s.material.shearModulus);
        m_wallStiffness.push_back(m_stiffness * m_shear.back() *
                                  std::pow(m_spacing.back(), m_dim - 1));
    }
    for (int a = 0; a < m_dim; ++a) {
        m_periodic[static_cast<std::size_t>(a)] = state.grid().periodic(a);
    }
    for (int f = 0; f < 2 * m_dim; ++f) {
        m_wall[static_cast<std::size_t>(f)] = boundary.touchable(f);
    }
    const std::size_t bodies = solids.size();
    m_wallGap.assign(bodies, kNone);
    m_bodyGap.assign(bodies, kNone);
    m_force.assign(bodies, Vec3::Zero());
}

std::vector<BodyContact::Point> BodyContact::gather(const Comm& comm,
                                                    const ParticleValues& solidFraction) const {
    // id, body, x: five words each (doubles as their bit patterns).
    std::vector<std::int64_t> mine;
    const ParticleContainer& particles = m_state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const std::span<const Real> phi = solidFraction.values(l, 0);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (phi[p] < kAttachedFraction || !m_boundaryParticles.near(set, p)) {
                continue;
            }
            mine.push_back(static_cast<std::int64_t>(set.ids()[p]));
            mine.push_back(set.bodies()[p]);
            for (int a = 0; a < 3; ++a) {
                double x = set.x(a)[p];
                std::int64_t word = 0;
                std::memcpy(&word, &x, sizeof word);
                mine.push_back(word);
            }
        }
    }
    const std::vector<std::int64_t> all = comm.allGatherv(mine);
    const std::size_t count = all.size() / 5;
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return all[5 * a] < all[5 * b]; });
    std::vector<Point> points;
    points.reserve(count);
    for (const std::size_t k : order) {
        Point q;
        q.body = static_cast<int>(all[5 * k + 1]);
        for (int a = 0; a < 3; ++a) {
            double x = 0.0;
            std::memcpy(&x, &all[5 * k + 2 + static_cast<std::size_t>(a)], sizeof x);
            q.x[a] = x;
        }
        points.push_back(q);
    }
    return points;
}

double BodyContact::push(double gap, double stiffness) const {
    if (!m_forcesOn || gap >= m_range) {
        return 0.0;
    }
    const double s = 1.0 - gap / m_range;
    return stiffness * s * s;
}

Vec3 BodyContact::separation(const Vec3& p, const Vec3& q) const {
    Vec3 d = p - q;
    for (int a = 0; a < m_dim; ++a) {
        if (m_periodic[static_cast<std::size_t>(a)]) {
            const double length = m_hi[a] - m_lo[a];
            d[a] -= length * std::round(d[a] / length);
        }
    }
    return d;
}

void BodyContact::wallTerms(const Comm& comm, const ParticleValues& solidFraction) {
    // Every particle, on its own rank: the nearest particle to a wall is a
    // boundary one anyway, and no gather is needed. The forces are summed
    // exactly, so their total does not depend on the partition.
    const std::size_t bodies = m_wallGap.size();
    std::vector<ExactSum> sums(m_wallForcesOn ? 3 * bodies : 0);
    const ParticleContainer& particles = m_state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const std::span<const Real> phi = solidFraction.values(l, 0);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (phi[p] < kAttachedFraction) {
                continue;
            }
            const auto b = static_cast<std::size_t>(set.bodies()[p]);
            const double k = m_wallStiffness[b];
            for (int f = 0; f < 2 * m_dim; ++f) {
                if (!m_wall[static_cast<std::size_t>(f)]) {
                    continue;
                }
                const int a = faceAxis(f);
                const bool low = faceSide(f) == 0;
                const double x = set.x(a)[p];
                const double gap = (low ? x - m_lo[a] : m_hi[a] - x) - 0.5 * m_spacing[b];
                m_wallGap[b] = std::min(m_wallGap[b], gap);
                if (m_wallForcesOn && gap < m_range) {
                    sums[3 * b + static_cast<std::size_t>(a)].add((low ? 1.0 : -1.0) *
                                                                  push(gap, k));
                }
            }
        }
    }
    m_wallGap = comm.minEach(m_wallGap);
    if (m_wallForcesOn) {
        const std::vector<double> total = comm.sumExactly(sums);
        for (std::size_t b = 0; b < bodies; ++b) {
            m_force[b] = Vec3(total[3 * b], total[3 * b + 1], total[3 * b + 2]);
        }
    }
}

void BodyContact::pairTerms(const std::vector<Point>& points) {
    // Bodies whose boundary boxes, widened by the reach, overlap are the only
    // candidates; of those, only the points of each that lie in the other's
    // widened box are paired (the facing caps). Points stay in id order and
    // pairs of bodies in index order, so the sums run in one fixed order.
    const std::size_t bodies = m_bodyGap.size();
    std::vector<Vec3> boxLo(bodies, Vec3::Constant(std::numeric_limits<double>::infinity()));
    std::vector<Vec3> boxHi(bodies, Vec3::Constant(-std::numeric_limits<double>::infinity()));
    std::vector<std::vector<std::size_t>> members(bodies);
    for (std::size_t n = 0; n < points.size(); ++n) {
        const auto b = static_cast<std::size_t>(points[n].body);
        boxLo[b] = boxLo[b].cwiseMin(points[n].x);
        boxHi[b] = boxHi[b].cwiseMax(points[n].x);
        members[b].push_back(n);
    }
    // The distance between the intervals [lo1, hi1] and [lo2, hi2] along axis
    // a: through the nearest image along a periodic axis (a body straddling
    // the seam has a box as long as the domain, and meets everything there).
    const auto apart = [&](int a, double lo1, double hi1, double lo2, double hi2) {
        return intervalGap(lo1, hi1, lo2, hi2, m_hi[a] - m_lo[a],
                           m_periodic[static_cast<std::size_t>(a)]);
    };
    const auto near = [&](const Vec3& x, std::size_t b) {
        for (int a = 0; a < m_dim; ++a) {
            if (apart(a, x[a], x[a], boxLo[b][a], boxHi[b][a]) > m_reach) {
                return false;
            }
        }
        return true;
    };
    std::vector<std::size_t> capA, capB;
    for (std::size_t a = 0; a < bodies; ++a) {
        for (std::size_t b = a + 1; b < bodies; ++b) {
            if (members[a].empty() || members[b].empty()) {
                continue;
            }
            bool overlap = true;
            for (int e = 0; e < m_dim; ++e) {
                overlap = overlap &&
                          apart(e, boxLo[a][e], boxHi[a][e], boxLo[b][e], boxHi[b][e]) <= m_reach;
            }
            if (!overlap) {
                continue;
            }
            capA.clear();
            capB.clear();
            for (const std::size_t n : members[a]) {
                if (near(points[n].x, b)) {
                    capA.push_back(n);
                }
            }
            for (const std::size_t n : members[b]) {
                if (near(points[n].x, a)) {
                    capB.push_back(n);
                }
            }
            const double spacing = 0.5 * (m_spacing[a] + m_spacing[b]);
            const double k =
                m_stiffness * 0.5 * (m_shear[a] + m_shear[b]) * std::pow(spacing, m_dim - 1);
            const auto pairUp = [&](const Vec3& d) {
                const double distance = d.norm();
                const double gap = distance - spacing;
                m_bodyGap[a] = std::min(m_bodyGap[a], gap);
                m_bodyGap[b] = std::min(m_bodyGap[b], gap);
                const double f = distance > 0.0 ? push(gap, k) : 0.0;
                if (f > 0.0) {
                    const Vec3 force = f / distance * d;
                    m_force[a] += force;
                    m_force[b] -= force;
                }
            };
            // Only pairs closer than the reach (gap) matter: those are
            // closer than reach + spacing, so binning the second cap on
            // cells that wide leaves each point of the first cap 3^d cells
            // to look in instead of the whole cap.
            const double side = m_reach + spacing;
            if (capA.empty() || !m_bins.build(points, capA, capB, side, *this)) {
                for (const std::size_t n :
                     capA) { // caps too long to bin through the periodic images
                    for (const std::size_t m : capB) {
                        pairUp(separation(points[n].x, points[m].x));
                    }
                }
                continue;
            }
            for (const std::size_t n : capA) {
                const Vec3 xn = m_bins.image(points[n].x);
                m_bins.forEachNear(xn, [&](const Vec3& xm) { pairUp(xn - xm); });
            }
        }
    }
}

bool BodyContact::CapBins::build(const std::vector<Point>& points,
                                 const std::vector<std::size_t>& first,
                                 const std::vector<std::size_t>& cap, double side,
                                 const BodyContact& contact) {
    m_dim = contact.m_dim;
    m_side = side;
    m_reference = points[first.front()].x;
    for (int a = 0; a < 3; ++a) {
        m_length[a] = contact.m_periodic[static_cast<std::size_t>(a)]
                          ? contact.m_hi[a] - contact.m_lo[a]
                          : 0.0;
    }
    // A pair closer than `side` is seen at its true images when the first
    // cap's images lie within half a period, less `side`, of each other.
    Vec3 firstLo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 firstHi = -firstLo;
    for (const std::size_t n : first) {
        const Vec3 y = image(points[n].x);
        firstLo = firstLo.cwiseMin(y);
        firstHi = firstHi.cwiseMax(y);
    }
    for (int a = 0; a < m_dim; ++a) {
        if (m_length[a] > 0.0 && firstHi[a] - firstLo[a] + side > 0.5 * m_length[a]) {
            return false;
        }
    }
    m_position.resize(cap.size());
    m_lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -m_lo;
    for (std::size_t c = 0; c < cap.size(); ++c) {
        m_position[c] = image(points[cap[c]].x);
        m_lo = m_lo.cwiseMin(m_position[c]);
        hi = hi.cwiseMax(m_position[c]);
    }
    std::size_t cells = 1;
    for (int a = 0; a < 3; ++a) {
        if (a >= m_dim || cap.empty()) {
            m_n[a] = 1;
            continue;
        }
        m_n[a] = static_cast<int>((hi[a] - m_lo[a]) / side) + 1;
        cells *= static_cast<std::size_t>(m_n[a]);
    }
    // Counting sort of the cap into the cells, each cell in cap order.
    m_start.assign(cells + 1, 0);
    m_cellOf.resize(cap.size());
    for (std::size_t c = 0; c < cap.size(); ++c) {
        m_cellOf[c] = cellIndex(m_position[c]);
        ++m_start[m_cellOf[c] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) {
        m_start[c + 1] += m_start[c];
    }
    m_items.resize(cap.size());
    std::vector<std::size_t> fill(m_start.begin(), m_start.end() - 1);
    for (std::size_t c = 0; c < cap.size(); ++c) {
        m_items[fill[m_cellOf[c]]++] = c;
    }
    return true;
}

Vec3 BodyContact::CapBins::image(const Vec3& x) const {
    Vec3 y = x;
    for (int a = 0; a < m_dim; ++a) {
        if (m_length[a] > 0.0) {
            y[a] -= m_length[a] * std::round((y[a] - m_reference[a]) / m_length[a]);
        }
    }
    return y;
}

std::size_t BodyContact::CapBins::cellIndex(const Vec3& y) const {
    std::size_t index = 0;
    for (int a = m_dim - 1; a >= 0; --a) {
        const int c =
            std::clamp(static_cast<int>(std::floor((y[a] - m_lo[a]) / m_side)), 0, m_n[a] - 1);
        index = index * static_cast<std::size_t>(m_n[a]) + static_cast<std::size_t>(c);
    }
    return index;
}

template <class Fn> void BodyContact::CapBins::forEachNear(const Vec3& y, Fn&& fn) const {
    int cell[3] = {0, 0, 0};
    for (int a = 0; a < m_dim; ++a) {
        cell[a] = static_cast<int>(std::floor((y[a] - m_lo[a]) / m_side));
    }
    const int reach3 = m_dim == 3 ? 1 : 0;
    for (int dk = -reach3; dk <= reach3; ++dk) {
        for (int dj = -1; dj <= 1; ++dj) {
            for (int di = -1; di <= 1; ++di) {
                const int c[3] = {cell[0] + di, cell[1] + dj, cell[2] + dk};
                bool inside = true;
                std::size_t index = 0;
                for (int a = m_dim - 1; a >= 0 && inside; --a) {
                    inside = c[a] >= 0 && c[a] < m_n[a];
                    index = index * static_cast<std::size_t>(m_n[a]) +
                            static_cast<std::size_t>(inside ? c[a] : 0);
                }
                if (!inside) {
                    continue;
                }
                for (std::size_t i = m_start[index]; i < m_start[index + 1]; ++i) {
                    fn(m_position[m_items[i]]);
                }
            }
        }
    }
}

void BodyContact::addWallForces(const std::vector<Vec3>& wall) {
    for (std::size_t b = 0; b < m_force.size(); ++b) {
        m_force[b] += wall[b];
    }
}

void BodyContact::evaluate(const Comm& comm, const ParticleValues& solidFraction) {
    std::fill(m_wallGap.begin(), m_wallGap.end(), kNone);
    std::fill(m_bodyGap.begin(), m_bodyGap.end(), kNone);
    std::fill(m_force.begin(), m_force.end(), Vec3::Zero());
    wallTerms(comm, solidFraction);
    if (m_bodyGap.size() > 1) {
        pairTerms(gather(comm, solidFraction)); // the pairs need every body's boundary particles
    }
    for (double& gap : m_bodyGap) {
        gap = gap < m_reach ? gap : kNone; // beyond the reach only some pairs were seen
    }
}

} // namespace cubefsi
