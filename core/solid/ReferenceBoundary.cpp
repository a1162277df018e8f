#include "core/solid/ReferenceBoundary.hpp"

#include "core/state/SolidSeeding.hpp"

namespace cubefsi {

ReferenceBoundary::ReferenceBoundary(const std::vector<SolidConfig>& solids, int dim,
                                     double reach) {
    for (const SolidConfig& s : solids) {
        m_shapes.push_back(shapeFromConfig(s.shape));
    }
    for (int k = dim == 3 ? -1 : 0; k <= (dim == 3 ? 1 : 0); ++k) {
        for (int j = -1; j <= 1; ++j) {
            for (int i = -1; i <= 1; ++i) {
                const Vec3 n(i, j, k);
                if (n.squaredNorm() > 0.0) {
                    m_probes.push_back(reach * n.normalized());
                }
            }
        }
    }
}

bool ReferenceBoundary::near(const ParticleSet& set, std::size_t p) const {
    const Shape& shape = m_shapes[static_cast<std::size_t>(set.bodies()[p])];
    const Vec3 X(set.refMap(0)[p], set.refMap(1)[p], set.refMap(2)[p]);
    for (const Vec3& probe : m_probes) {
        if (!shape.contains(X + probe)) {
            return true;
        }
    }
    return false;
}

} // namespace cubefsi
