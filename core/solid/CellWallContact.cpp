#include "core/solid/CellWallContact.hpp"

#include "cube/CellLoops.hpp"

#include <algorithm>
#include <cmath>

namespace cubefsi {

double CellWallContact::pushFraction(double phi) {
    const double s =
        std::clamp((phi - kNoPushFraction) / (kFullPushFraction - kNoPushFraction), 0.0, 1.0);
    return s * s * (3.0 - 2.0 * s);
}

CellWallContact::CellWallContact(const std::vector<SolidConfig>& solids,
                                 const ContactConfig& contact, const BoundaryConfig& boundary,
                                 const SimulationState& state)
    : m_state(state), m_range(contact.range * state.grid().dx()) {
    const double h = state.grid().dx();
    for (const SolidConfig& s : solids) {
        m_stiffness.push_back(contact.stiffness * s.material.shearModulus *
                              std::pow(h, state.dimension() - 1));
    }
    for (int f = 0; f < 2 * state.dimension(); ++f) {
        m_wall[static_cast<std::size_t>(f)] = boundary.touchable(f);
    }
}

bool CellWallContact::reachesRows(const Vec3& lo, const Vec3& hi) const {
    const CubeGrid& grid = m_state.grid();
    const double reach = m_range + 2.5 * grid.dx();
    for (int f = 0; f < 2 * m_state.dimension(); ++f) {
        const int a = faceAxis(f);
        const double distance = faceSide(f) == 0 ? lo[a] - grid.lo()[a] : grid.hi()[a] - hi[a];
        if (m_wall[static_cast<std::size_t>(f)] && distance < reach) {
            return true;
        }
    }
    return false;
}

void CellWallContact::add(const Field& phi, const Field& phiGroup, const BodyGroups* groups,
                          int group, std::vector<ExactSum>& sums) const {
    const CubeLayout& L = m_state.layout();
    const CubeGrid& grid = m_state.grid();
    const Real h = grid.dx();
    const int dim = m_state.dimension();
    for (int f = 0; f < 2 * dim; ++f) {
        if (!m_wall[static_cast<std::size_t>(f)]) {
            continue;
        }
        const int a = faceAxis(f);
        const bool low = faceSide(f) == 0;
        const double sign = low ? 1.0 : -1.0;
        forEachOwnedCube(grid, m_state.partition(), [&](const OwnedCube& cube) {
            if (!cube.isBoundaryFace(f)) {
                return;
            }
            const Vec3& lo = cube.lo;
            const ConstFieldView all = phi.view(cube.local);
            const ConstFieldView mine = phiGroup.view(cube.local);
            int body = groups == nullptr ? 0 : groups->members(group).front();
            for (int row = 0; row < L.n && row * h < m_range; ++row) {
                const double closeness = 1.0 - row * h / m_range;
                int boxLo[3] = {0, 0, 0};
                int boxHi[3] = {L.n, L.n, L.nz()};
                boxLo[a] = low ? row : L.n - 1 - row;
                boxHi[a] = boxLo[a] + 1;
                forEachCellInBox(boxLo, boxHi, [&](int i, int j, int k) {
                    const double total = all(i, j, k);
                    const double share = mine(i, j, k);
                    if (total <= kNoPushFraction || share <= 0.0) {
                        return;
                    }
                    if (groups != nullptr) {
                        body = groups->depositingBody(
                            group, lo + Vec3(i + 0.5, j + 0.5, k + 0.5) * h, body);
                    }
                    const auto b = static_cast<std::size_t>(body);
                    const double push = m_stiffness[b] * pushFraction(total) * closeness *
                                        closeness * share / total;
                    sums[3 * b + static_cast<std::size_t>(a)].add(sign * push);
                });
            }
        });
    }
}

} // namespace cubefsi
