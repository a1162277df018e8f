// CaseSolids: reads the case's solids (a list, or one map) into
// config.solids, after the domain (which gives the dimension).
#pragma once

#include "io/CaseConfig.hpp"
#include "io/CaseReader.hpp"

namespace cubefsi {

void readSolids(NodeReader& root, CaseConfig& c);

} // namespace cubefsi
