// A planted sibling include: the fluid does not see the solid.
#pragma once

#include "core/solid/Solid.hpp"
