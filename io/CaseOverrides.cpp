#include "io/CaseOverrides.hpp"

#include "core/base/Error.hpp"

#include <string>
#include <vector>

namespace cubefsi {

namespace {

std::string trim(const std::string& s) {
    std::size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) {
        return {};
    }
    std::size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> splitPath(const std::string& path, const std::string& original) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        std::size_t dot = path.find('.', start);
        std::string part =
            path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
        if (part.empty()) {
            throw InputError("--set '" + original + "': empty name in key path '" + path +
                             "'; expected key.path=value, e.g. --set fluid.viscosity=0.01");
        }
        parts.push_back(part);
        if (dot == std::string::npos) {
            return parts;
        }
        start = dot + 1;
    }
}

bool isIndex(const std::string& s) {
    return !s.empty() && s.size() < 10 &&
           std::all_of(s.begin(), s.end(), [](unsigned char ch) { return std::isdigit(ch) != 0; });
}

YAML::Node parseOverrideValue(const Override& o) {
    if (const std::optional<YamlTextProblem> p = findYamlTextProblem(o.value)) {
        throw InputError("--set '" + o.path + "=" + o.value + "': line " +
                         std::to_string(p->mark.line + 1) + " of the value: " + p->message);
    }
    try {
        return YAML::Load(o.value);
    } catch (const YAML::Exception& e) {
        throw InputError("--set '" + o.path + "=" + o.value + "': the value is not valid YAML (" +
                         e.msg +
                         "); write numbers, true/false, quoted strings or lists like [1, 2]");
    }
}

} // namespace

void applyOverride(const YamlSource& src, YAML::Node& root, const Override& o) {
    const std::vector<std::string> parts = splitPath(o.path, o.path + "=" + o.value);
    // Marks are dropped so that messages about this value name the --set.
    const YAML::Node value = copyWithoutMarks(parseOverrideValue(o));

    YAML::Node cur;
    cur.reset(root);
    std::string walked;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const std::string& part = parts[i];
        const std::string here = walked.empty() ? part : walked + "." + part;
        const bool last = i + 1 == parts.size();
        YAML::Node next;
        if (cur.IsSequence()) {
            if (!isIndex(part)) {
                src.fail(YAML::Mark::null_mark(), here,
                         "'" + part + "' is not an index; " + walked + " is a list, use 0, 1, ...");
            }
            std::size_t index = std::stoul(part);
            if (index >= cur.size()) {
                const std::size_t n = cur.size();
                const std::string valid = n == 0   ? "no entries"
                                          : n == 1 ? "1 entry (index 0)"
                                                   : std::to_string(n) + " entries (indices 0 to " +
                                                         std::to_string(n - 1) + ")";
                src.fail(YAML::Mark::null_mark(), here,
                         "index " + part + " is out of range; " + walked + " has " + valid);
            }
            if (last) {
                cur[index] = value;
                return;
            }
            next.reset(cur[index]);
        } else if (cur.IsMap() || cur.IsNull() || !cur.IsDefined()) {
            if (last) {
                if (value.IsNull()) {
                    // A null value removes the key, so that e.g. dt can be swapped for cfl.
                    cur.remove(part);
                } else {
                    cur[part] = value;
                }
                return;
            }
            next.reset(cur[part]);
            if (!next.IsDefined() || next.IsNull()) {
                if (isIndex(parts[i + 1])) {
                    // An index into a list that is not there: nothing to override.
                    src.fail(YAML::Mark::null_mark(), here + "." + parts[i + 1],
                             "index " + parts[i + 1] + " is out of range; " + here +
                                 " has no entries");
                }
                cur[part] = YAML::Node(YAML::NodeType::Map);
                next.reset(cur[part]);
            }
        } else {
            src.fail(YAML::Mark::null_mark(), here,
                     walked + " is a single value, not a map; cannot set '" + part + "' inside it");
        }
        cur.reset(next);
        walked = here;
    }
}

Override parseOverride(const std::string& keyEqualsValue) {
    const std::size_t eq = keyEqualsValue.find('=');
    if (eq == std::string::npos) {
        throw InputError(
            "--set '" + keyEqualsValue +
            "': missing '='; expected key.path=value, e.g. --set fluid.viscosity=0.01");
    }
    Override o;
    o.path = trim(keyEqualsValue.substr(0, eq));
    o.value = keyEqualsValue.substr(eq + 1);
    if (o.path.empty()) {
        throw InputError("--set '" + keyEqualsValue +
                         "': the key path before '=' is empty; expected key.path=value, e.g. --set "
                         "fluid.viscosity=0.01");
    }
    splitPath(o.path, keyEqualsValue);
    parseOverrideValue(o);
    return o;
}

} // namespace cubefsi
