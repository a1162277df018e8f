#include "app/RestartCase.hpp"

#include "core/base/Error.hpp"

namespace cubefsi {

namespace {

bool startsWith(const std::string& text, const std::string& prefix) {
    return text.rfind(prefix, 0) == 0;
}

// Keys that fix the state's layout: the mesh, the domain, the bodies (their
// shape and particles) and what the particles carry (the deformation model);
// a body's material may change.
bool fixedByCheckpoint(const std::string& key) {
    if (startsWith(key, "domain") || startsWith(key, "mesh") || key == "solid_model.deformation") {
        return true;
    }
    if (!startsWith(key, "solids")) {
        return false;
    }
    const std::size_t dot = key.find('.', 7); // after "solids.N"
    return dot == std::string::npos || !startsWith(key.substr(dot + 1), "material");
}

std::string joined(const std::vector<std::string>& keys) {
    std::string text;
    for (std::size_t n = 0; n < keys.size() && n < 8; ++n) {
        text += (n == 0 ? "" : ", ") + keys[n];
    }
    return keys.size() > 8 ? text + ", ..." : text;
}

} // namespace

CaseConfig restartCase(const CaseConfig& fromFile, const CheckpointHeader& header,
                       const std::string& checkpoint, const std::vector<Override>& overrides,
                       std::ostream& out) {
    const std::string source = checkpoint + " (its stored case)";
    const CaseConfig stored = parseCase(header.caseText, source);
    const CaseConfig config = parseCase(header.caseText, source, overrides);
    std::vector<std::string> fixed;
    for (const std::string& key : differingKeys(stored, config)) {
        if (fixedByCheckpoint(key)) {
            fixed.push_back(key);
        }
    }
    if (!fixed.empty()) {
        throw InputError("--set " + joined(fixed) + ": cannot change on a restart from '" +
                         checkpoint +
                         "' (the checkpoint's state is laid out for its mesh, domain, bodies and "
                         "deformation model); only other keys, "
                         "e.g. time.end, may change");
    }
    // The name says which case this is; its mesh may differ from the case
    // file's when the first run set it with --set.
    if (fromFile.name != stored.name) {
        throw IoError("'" + checkpoint + "' is from another case: it was written by case '" +
                      stored.name + "', the case file is '" + fromFile.name + "'");
    }
    const std::vector<std::string> differ = differingKeys(fromFile, config);
    if (!differ.empty()) {
        out << "note: the case file differs from the case stored in the checkpoint in "
            << joined(differ) << "; the stored case is run (change a key with --set KEY=VALUE)\n";
    }
    return config;
}

} // namespace cubefsi
