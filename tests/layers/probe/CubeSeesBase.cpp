// Built by the layers_build_* tests: the cube library's include roots show it
// the layer below (core/base) ...
#include "core/base/Error.hpp"
#include "cube/Field.hpp"

int cubefsiLayerProbe() {
    return 0;
}
