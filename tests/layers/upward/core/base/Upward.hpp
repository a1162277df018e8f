// A planted upward include: the layer check must refuse this tree.
#pragma once
#include "cube/Field.hpp"
