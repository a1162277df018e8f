// ReferenceBoundary: which particles lie at a body's boundary, judged in the
// reference configuration: a particle is near the boundary when its
// reference position X is within a distance `reach` of the outside of its
// body's shape (one of the 3^d - 1 points X + reach n is outside the shape,
// n the unit vectors towards a lattice point's neighbours). A property of
// the seeding, not of the motion: the same particles for the whole run.
// Local and pure.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "particles/ParticleSet.hpp"
#include "particles/Shape.hpp"

#include <vector>

namespace cubefsi {

class ReferenceBoundary {
public:
    ReferenceBoundary(const std::vector<SolidConfig>& solids, int dim, double reach);

    bool near(const ParticleSet& set, std::size_t p) const;

private:
    std::vector<Shape> m_shapes; // per body, reference configuration
    std::vector<Vec3> m_probes;  // reach n for the 3^d - 1 directions n
};

} // namespace cubefsi
