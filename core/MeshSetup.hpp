// MeshSetup: the mesh objects of a case (CubeGrid, boundary faces) from its
// validated parameters. Local and deterministic.
#pragma once

#include "core/CaseParameters.hpp"
#include "cube/BoundaryFill.hpp"
#include "cube/CubeGrid.hpp"

#include <array>

namespace cubefsi {

CubeGrid makeGrid(const CaseConfig& config);
std::array<FaceBoundary, kNumFaces> makeFaceBoundaries(const CaseConfig& config);

} // namespace cubefsi
