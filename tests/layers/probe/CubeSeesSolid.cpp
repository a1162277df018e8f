// ... and not a layer above: this include must not compile.
#include "core/solid/Solid.hpp"

int cubefsiLayerProbe() {
    return 0;
}
