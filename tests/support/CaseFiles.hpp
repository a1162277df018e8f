// The case files of cases/ as the tests run them: read through io/ (the
// reader the executable uses), with --set-style overrides that scale a case
// to a test's resolution and end time. Tests that include this link
// cubefsi_io.
#pragma once

#include "io/CaseConfig.hpp"

#include <cstdio>
#include <string>
#include <vector>

namespace cubefsi::test {

// cases/<file> with the overrides "key=value" applied in order, as
// `cubefsi <file> --set key=value ...` would run it.
inline CaseConfig loadCaseFile(const std::string& file,
                               const std::vector<std::string>& settings = {}) {
    std::vector<Override> overrides;
    overrides.reserve(settings.size());
    for (const std::string& s : settings) {
        overrides.push_back(parseOverride(s));
    }
    return loadCase(std::string(CUBEFSI_SOURCE_DIR) + "/cases/" + file, overrides);
}

// `value` as text that reads back exactly (17 significant digits), so a
// computed step or end time reaches the case unchanged.
inline std::string exactText(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return text;
}

// "key=value" with the value as exactText.
inline std::string setting(const std::string& key, double value) {
    return key + "=" + exactText(value);
}

} // namespace cubefsi::test
