// CaseOverrides: the command line's --set key.path=value applied to the
// case's YAML before it is read (parseOverride, declared in CaseConfig.hpp,
// checks the text; applyOverride places the value).
#pragma once

#include "io/CaseConfig.hpp"
#include "io/CaseReader.hpp"

#include <yaml-cpp/yaml.h>

namespace cubefsi {

// Sets root's node at o.path to o.value, creating maps on the way; a null
// value removes the key; a list index must exist. Errors name the key path
// and the --set.
void applyOverride(const YamlSource& src, YAML::Node& root, const Override& o);

} // namespace cubefsi
