// ... and not a layer above: this include must not compile.
#include "core/solid/SolidModel.hpp"

int cubefsiLayerProbe() { return 0; }
