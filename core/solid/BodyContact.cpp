#include "core/solid/BodyContact.hpp"

#include "core/base/ExactSum.hpp"

#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numeric>

namespace cubefsi {

BodyContact::BodyContact(const CaseConfig& config, const SimulationState& state)
    : m_state(state), m_boundaryParticles(config, 2.0 * state.grid().dx()), m_forcesOn(config.contact.enabled),
      m_dim(state.dimension()), m_range(config.contact.range * state.grid().dx()),
      m_reach(4.0 * state.grid().dx() + config.contact.range * state.grid().dx()),
      m_stiffness(config.contact.stiffness), m_lo(state.grid().lo()), m_hi(state.grid().hi()) {
    const double h = state.grid().dx();
    for (const SolidConfig& s : config.solids) {
        double spacing = 0.0;
        for (int a = 0; a < m_dim; ++a) {
            spacing += h / s.particlesPerCell[static_cast<std::size_t>(a)];
        }
        m_spacing.push_back(spacing / m_dim);
        m_shear.push_back(s.material.shearModulus);
    }
    for (int a = 0; a < m_dim; ++a) {
        m_periodic[static_cast<std::size_t>(a)] = state.grid().periodic(a);
    }
    for (int f = 0; f < 2 * m_dim; ++f) {
        const FaceType type = config.boundary.faces[static_cast<std::size_t>(f)].type;
        m_wall[static_cast<std::size_t>(f)] = type == FaceType::Wall || type == FaceType::Slip;
    }
    const std::size_t bodies = config.solids.size();
    m_wallGap.assign(bodies, kNone);
    m_bodyGap.assign(bodies, kNone);
    m_force.assign(bodies, Vec3::Zero());
}

std::vector<BodyContact::Point> BodyContact::gather(const Comm& comm) const {
    // id, body, x: five words each (doubles as their bit patterns).
    std::vector<std::int64_t> mine;
    const ParticleContainer& particles = m_state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            if (!m_boundaryParticles.near(set, p)) {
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
    const int n = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(comm.size()));
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm.raw());
    std::vector<int> displs(counts.size(), 0);
    for (std::size_t r = 1; r < counts.size(); ++r) {
        displs[r] = displs[r - 1] + counts[r - 1];
    }
    std::vector<std::int64_t> all(static_cast<std::size_t>(displs.back() + counts.back()));
    MPI_Allgatherv(mine.data(), n, MPI_INT64_T, all.data(), counts.data(), displs.data(), MPI_INT64_T, comm.raw());
    const std::size_t count = all.size() / 5;
    std::vector<std::size_t> order(count);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return all[5 * a] < all[5 * b]; });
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

void BodyContact::wallTerms(const Comm& comm) {
    // Every particle, on its own rank: the nearest particle to a wall is a
    // boundary one anyway, and no gather is needed. The forces are summed
    // exactly, so their total does not depend on the partition.
    const std::size_t bodies = m_wallGap.size();
    std::vector<ExactSum> sums(m_forcesOn ? 3 * bodies : 0);
    const ParticleContainer& particles = m_state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        for (std::size_t p = 0; p < set.size(); ++p) {
            const auto b = static_cast<std::size_t>(set.bodies()[p]);
            const double k = m_stiffness * m_shear[b] * std::pow(m_spacing[b], m_dim - 1);
            for (int f = 0; f < 2 * m_dim; ++f) {
                if (!m_wall[static_cast<std::size_t>(f)]) {
                    continue;
                }
                const int a = faceAxis(f);
                const bool low = faceSide(f) == 0;
                const double x = set.x(a)[p];
                const double gap = (low ? x - m_lo[a] : m_hi[a] - x) - 0.5 * m_spacing[b];
                m_wallGap[b] = std::min(m_wallGap[b], gap);
                if (m_forcesOn && gap < m_range) {
                    sums[3 * b + static_cast<std::size_t>(a)].add((low ? 1.0 : -1.0) * push(gap, k));
                }
            }
        }
    }
    MPI_Allreduce(MPI_IN_PLACE, m_wallGap.data(), static_cast<int>(bodies), MPI_DOUBLE, MPI_MIN, comm.raw());
    if (m_forcesOn) {
        const std::vector<double> total = comm.sumExactly(sums);
        for (std::size_t b = 0; b < bodies; ++b) {
            m_force[b] = Vec3(total[3 * b], total[3 * b + 1], total[3 * b + 2]);
        }
    }
}

void BodyContact::pairTerms(const std::vector<Point>& points) {
    // A hash of cells at least the search reach wide: every pair within the
    // reach lies in neighbouring cells.
    std::array<int, 3> cells{1, 1, 1};
    Vec3 width = Vec3::Ones();
    for (int a = 0; a < m_dim; ++a) {
        const double length = m_hi[a] - m_lo[a];
        cells[static_cast<std::size_t>(a)] = std::max(1, static_cast<int>(std::floor(length / m_reach)));
        width[a] = length / cells[static_cast<std::size_t>(a)];
    }
    const auto cellOf = [&](const Vec3& x, int a) {
        const int c = static_cast<int>(std::floor((x[a] - m_lo[a]) / width[a]));
        return std::clamp(c, 0, cells[static_cast<std::size_t>(a)] - 1);
    };
    const auto keyOf = [&](int i, int j, int k) {
        return static_cast<long long>(i) + cells[0] * (static_cast<long long>(j) + cells[1] * static_cast<long long>(k));
    };
    std::vector<std::pair<long long, std::size_t>> byCell(points.size());
    for (std::size_t n = 0; n < points.size(); ++n) {
        const Vec3& x = points[n].x;
        byCell[n] = {keyOf(cellOf(x, 0), cellOf(x, 1), m_dim == 3 ? cellOf(x, 2) : 0), n};
    }
    std::sort(byCell.begin(), byCell.end());
    std::vector<long long> neighbours;
    for (std::size_t n = 0; n < points.size(); ++n) {
        const Point& p = points[n];
        const int ci[3] = {cellOf(p.x, 0), cellOf(p.x, 1), m_dim == 3 ? cellOf(p.x, 2) : 0};
        neighbours.clear();
        for (int dk = m_dim == 3 ? -1 : 0; dk <= (m_dim == 3 ? 1 : 0); ++dk) {
            for (int dj = -1; dj <= 1; ++dj) {
                for (int di = -1; di <= 1; ++di) {
                    int c[3] = {ci[0] + di, ci[1] + dj, ci[2] + dk};
                    bool inside = true;
                    for (int a = 0; a < m_dim; ++a) {
                        const int count = cells[static_cast<std::size_t>(a)];
                        if (m_periodic[static_cast<std::size_t>(a)]) {
                            c[a] = (c[a] % count + count) % count;
                        } else {
                            inside = inside && c[a] >= 0 && c[a] < count;
                        }
                    }
                    if (inside) {
                        neighbours.push_back(keyOf(c[0], c[1], c[2]));
                    }
                }
            }
        }
        // A periodic axis of fewer than three cells wraps onto the same cell.
        std::sort(neighbours.begin(), neighbours.end());
        neighbours.erase(std::unique(neighbours.begin(), neighbours.end()), neighbours.end());
        const auto a = static_cast<std::size_t>(p.body);
        for (const long long key : neighbours) {
            auto it = std::lower_bound(byCell.begin(), byCell.end(), std::pair<long long, std::size_t>{key, 0});
            for (; it != byCell.end() && it->first == key; ++it) {
                const std::size_t m = it->second;
                const Point& q = points[m];
                if (m <= n || q.body == p.body) {
                    continue; // each pair once (the later point finds the earlier one)
                }
                const auto b = static_cast<std::size_t>(q.body);
                const Vec3 d = separation(p.x, q.x);
                const double distance = d.norm();
                const double spacing = 0.5 * (m_spacing[a] + m_spacing[b]);
                const double gap = distance - spacing;
                m_bodyGap[a] = std::min(m_bodyGap[a], gap);
                m_bodyGap[b] = std::min(m_bodyGap[b], gap);
                const double k = m_stiffness * 0.5 * (m_shear[a] + m_shear[b]) * std::pow(spacing, m_dim - 1);
                const double f = distance > 0.0 ? push(gap, k) : 0.0;
                if (f > 0.0) {
                    const Vec3 force = f / distance * d;
                    m_force[a] += force;
                    m_force[b] -= force;
                }
            }
        }
    }
}

void BodyContact::evaluate(const Comm& comm) {
    std::fill(m_wallGap.begin(), m_wallGap.end(), kNone);
    std::fill(m_bodyGap.begin(), m_bodyGap.end(), kNone);
    std::fill(m_force.begin(), m_force.end(), Vec3::Zero());
    wallTerms(comm);
    if (m_bodyGap.size() > 1) {
        pairTerms(gather(comm)); // the pairs need every body's boundary particles
    }
    for (double& gap : m_bodyGap) {
        gap = gap < m_reach ? gap : kNone; // beyond the reach the hash saw only some pairs
    }
}

} // namespace cubefsi
