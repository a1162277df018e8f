#include "core/solid/BodyGroups.hpp"

#include "core/base/Error.hpp"

#include <mpi.h>

#include <algorithm>
#include <limits>
#include <string>

namespace cubefsi {

double intervalGap(double lo1, double hi1, double lo2, double hi2, double length, bool periodic) {
    double gap = std::max({0.0, lo2 - hi1, lo1 - hi2});
    if (periodic) {
        for (const double shift : {-length, length}) {
            gap = std::min(gap, std::max({0.0, lo2 + shift - hi1, lo1 - hi2 - shift}));
        }
    }
    return gap;
}

BodyGroups::BodyGroups(const CubeGrid& grid, int bodies, double reach)
    : m_dim(grid.dimension()), m_bodies(bodies), m_reach(reach), m_length(grid.hi() - grid.lo()),
      m_lo(static_cast<std::size_t>(bodies)), m_hi(static_cast<std::size_t>(bodies)),
      m_groupOf(static_cast<std::size_t>(bodies), 0) {
    for (int a = 0; a < 3; ++a) {
        m_periodic[static_cast<std::size_t>(a)] = a < m_dim && grid.periodic(a);
    }
}

void BodyGroups::update(const ParticleContainer& particles, const Comm& comm) {
    const auto bodies = static_cast<std::size_t>(m_bodies);
    // min of lo and of -hi per body and axis, in one reduction.
    std::vector<double> extent(6 * bodies, std::numeric_limits<double>::infinity());
    for (int l = 0; l < particles.numSets(); ++l) {
        const ParticleSet& set = particles.set(l);
        const std::span<const int> body = set.bodies();
        for (int a = 0; a < m_dim; ++a) {
            const std::span<const Real> x = set.x(a);
            for (std::size_t p = 0; p < x.size(); ++p) {
                double* e = &extent[6 * static_cast<std::size_t>(body[p])];
                e[a] = std::min(e[a], x[p]);
                e[3 + a] = std::min(e[3 + a], -x[p]);
            }
        }
    }
    extent = comm.minEach(extent);
    for (std::size_t b = 0; b < bodies; ++b) {
        for (int a = 0; a < 3; ++a) {
            m_lo[b][a] = a < m_dim ? extent[6 * b + static_cast<std::size_t>(a)] : 0.0;
            m_hi[b][a] = a < m_dim ? -extent[6 * b + 3 + static_cast<std::size_t>(a)] : 0.0;
        }
    }
    const auto conflict = [&](std::size_t b, std::size_t c) {
        for (int a = 0; a < m_dim; ++a) {
            if (intervalGap(m_lo[b][a], m_hi[b][a], m_lo[c][a], m_hi[c][a], m_length[a],
                            m_periodic[static_cast<std::size_t>(a)]) > 2.0 * m_reach) {
                return false;
            }
        }
        return true;
    };
    m_members.clear();
    std::vector<char> taken;
    for (std::size_t b = 0; b < bodies; ++b) {
        taken.assign(m_members.size() + 1, 0);
        for (std::size_t c = 0; c < b; ++c) {
            if (conflict(b, c)) {
                taken[static_cast<std::size_t>(m_groupOf[c])] = 1;
            }
        }
        const auto group =
            static_cast<std::size_t>(std::find(taken.begin(), taken.end(), 0) - taken.begin());
        if (group == m_members.size()) {
            m_members.emplace_back();
        }
        m_members[group].push_back(static_cast<int>(b));
        m_groupOf[b] = static_cast<int>(group);
    }
}

bool BodyGroups::withinWidened(int body, const Vec3& x) const {
    const auto b = static_cast<std::size_t>(body);
    for (int a = 0; a < m_dim; ++a) {
        if (intervalGap(x[a], x[a], m_lo[b][a], m_hi[b][a], m_length[a],
                        m_periodic[static_cast<std::size_t>(a)]) > m_reach) {
            return false;
        }
    }
    return true;
}

int BodyGroups::bodyAt(int group, const Vec3& x, int hint) const {
    if (hint >= 0 && m_groupOf[static_cast<std::size_t>(hint)] == group && withinWidened(hint, x)) {
        return hint;
    }
    for (const int b : m_members[static_cast<std::size_t>(group)]) {
        if (withinWidened(b, x)) {
            return b;
        }
    }
    return -1;
}

int BodyGroups::depositingBody(int group, const Vec3& x, int hint) const {
    const std::vector<int>& members = m_members[static_cast<std::size_t>(group)];
    if (members.size() == 1) {
        return members.front(); // every deposit of the group is that body's
    }
    const int body = bodyAt(group, x, hint);
    if (body < 0) {
        throw InternalError(
            "BodyGroups: a deposit of group " + std::to_string(group) + " at (" +
            std::to_string(x[0]) + ", " + std::to_string(x[1]) + ", " + std::to_string(x[2]) +
            ") lies outside its bodies' widened boxes (the reach is below a kernel's)");
    }
    return body;
}

} // namespace cubefsi
