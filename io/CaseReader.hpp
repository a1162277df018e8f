// CaseReader: typed, located access to a YAML tree, used by CaseConfig.
//
// NodeReader wraps one YAML map plus its dotted key path. The schema code asks
// for each key it knows (get / require / getEnum / section ...) and then calls
// finish(), which rejects every key that was never asked for. The allowed keys
// are therefore exactly the keys the schema code reads, written in one place.
// Run in recording mode, the same schema code lists those keys with their
// types and defaults (caseSchema(), docs/case-reference.md).
//
// Every failure is an InputError of the form
//   <source>:<line>:<col>: <key.path>: <what is wrong>; <what is allowed>
// or, for nodes that came from a command-line override (they carry no mark),
//   <source>: --set <key.path>: <what is wrong>; <what is allowed>
#pragma once

#include "core/base/EnumNames.hpp"

#include <yaml-cpp/yaml.h>

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace cubefsi {

// Names the text being read and turns node positions into message prefixes.
class YamlSource {
public:
    explicit YamlSource(std::string name) : m_name(std::move(name)) {}
    const std::string& name() const { return m_name; }

    // "<source>:<line>:<col>: <path>: " or "<source>: --set <path>: ".
    std::string where(const YAML::Mark& mark, const std::string& path) const;
    [[noreturn]] void fail(const YAML::Mark& mark, const std::string& path,
                           const std::string& message) const;
    [[noreturn]] void fail(const YAML::Node& at, const std::string& path,
                           const std::string& message) const;

private:
    std::string m_name;
};

// Allowed interval for a number; unbounded sides are std::nullopt.
struct Range {
    std::optional<double> lo;
    std::optional<double> hi;
    bool loOpen = false;
    bool hiOpen = false;

    static Range any() { return {}; }
    static Range atLeast(double v) { return {v, std::nullopt, false, false}; }
    static Range greaterThan(double v) { return {v, std::nullopt, true, false}; }
    static Range closed(double a, double b) { return {a, b, false, false}; }
    static Range open(double a, double b) { return {a, b, true, true}; }
    static Range openClosed(double a, double b) { return {a, b, true, false}; }

    bool contains(double v) const;
    bool unbounded() const { return !lo && !hi; }
    std::string describe() const; // ">= 0", "> 0", "in (0, 1]"
};

// Shortest text that reads back to exactly the same double.
std::string formatNumber(double value);

// Closest candidate to `word` (edit distance <= 2, or equal ignoring case, or
// one a prefix of the other), or an empty string when none is close.
std::string suggest(const std::string& word, const std::vector<std::string>& candidates);

// Joins names as "a, b, c".
std::string joinNames(const std::vector<std::string>& names);

// Short description of what a node is, for "got ..." in messages.
std::string describeNode(const YAML::Node& node);

// Scalar conversions with located errors. `path` names the node in messages.
double readNumber(const YamlSource& src, const YAML::Node& node, const std::string& path,
                  const Range& range = Range::any());
long long readInteger(const YamlSource& src, const YAML::Node& node, const std::string& path,
                      const Range& range = Range::any());
bool readBool(const YamlSource& src, const YAML::Node& node, const std::string& path);
std::string readString(const YamlSource& src, const YAML::Node& node, const std::string& path);

// Problems of YAML text that yaml-cpp reports badly or not at all, found
// without building its tree:
//   - a tab in the indentation of a line (yaml-cpp says "illegal map
//     value"); looked for only when the text does not parse, since a tab
//     inside a flow list or a block scalar is legal;
//   - aliases (*name) that repeat more than kMaxAliasedNodes nodes in all: an
//     alias bomb of a few hundred bytes stands for billions of nodes, which
//     every copy or emit of the tree would expand.
// The mark locates the offending line (0-based, as yaml-cpp's marks).
struct YamlTextProblem {
    YAML::Mark mark;
    std::string message;
};
constexpr long long kMaxAliasedNodes = 10000;
std::optional<YamlTextProblem> findYamlTextProblem(const std::string& text);

// A copy of `node` whose nodes carry no mark, so that messages about values
// that came from a --set override say so instead of pointing into the file.
YAML::Node copyWithoutMarks(const YAML::Node& node);

// One key of the case-file schema as the schema code asks for it, recorded by
// a NodeReader in recording mode. Entries of a list are written "[]"
// ("solids[].name"), a key that stands for several names "<...>"
// ("boundary.<face>.type").
struct SchemaKey {
    std::string path;
    std::string type; // "number", "integer", "name", "map", ...
    // The value get() leaves when the key is absent; "" when there is none:
    // a required key, a map, or a default outside the key's range (such as
    // 0 for "not given").
    std::string defaultValue;
    std::string allowed; // a range ("> 0") or the names allowed; "" for any value of the type
    bool required = false;
    std::string onlyWhen; // "type is circle, sphere" when only some variants take the key
};

// The keys recorded, in the order the schema asks for them. A key asked for
// again (by another variant of a section) is kept once, its variants joined.
class SchemaRecorder {
public:
    void add(SchemaKey key);
    // Sets `allowed` or `defaultValue` of the key recorded at `path`;
    // InternalError if none is.
    void setAllowed(const std::string& path, const std::string& allowed);
    void setDefault(const std::string& path, const std::string& defaultValue);
    const std::vector<SchemaKey>& keys() const { return m_keys; }

private:
    SchemaKey& recorded(const std::string& path); // InternalError if not recorded
    std::vector<SchemaKey> m_keys;
};

class NodeReader {
public:
    // `node` must be a map, or null / undefined (read as an empty map).
    // `keyMark` locates the key that names this map, used when the map itself
    // has no useful mark (an empty value).
    NodeReader(const YamlSource& source, const YAML::Node& node, std::string path,
               const YAML::Mark& keyMark = YAML::Mark::null_mark());

    // Recording mode: reads no YAML; every get / require / section ... records
    // its key (type, default as given, range or names, required) in
    // `recorder` and finds the key absent, so the schema code runs on its
    // defaults. get / getEnum / getVector return false, has() is false,
    // value() is undefined, section() returns a recording reader, finish()
    // accepts. Checks of the values read must be skipped when recording():
    // they would judge defaults, not input.
    NodeReader(SchemaRecorder& recorder, const YamlSource& source, std::string path);
    bool recording() const { return m_recorder != nullptr; }

    // Recording mode only: a reader for `name` below this one that stands
    // for several keys or list entries ("<face>", or "[]" appended to a list
    // key), recorded as a `type` with the names `allowed`.
    NodeReader recordPlaceholder(const std::string& name, const std::string& type,
                                 const std::string& allowed);
    // Recording mode only: the keys recorded from now on are taken only when
    // `key` is `value` (the variants of a shape).
    void recordOnlyWhen(const std::string& key, const std::string& value);
    // The values a key allows when the schema code checks them itself (not
    // through a Range or choices); recorded for the key already asked for,
    // nothing outside recording mode.
    void recordAllowed(const std::string& key, const std::string& allowed);
    // Likewise the default, when the value get() leaves is not one (a key
    // that only counts when given); "" for none.
    void recordDefault(const std::string& key, const std::string& defaultValue);

    const YamlSource& source() const { return *m_source; }
    const std::string& path() const { return m_path; }
    std::string pathOf(const std::string& key) const;

    // Each of these records `key` as allowed at this level.
    bool has(const std::string& key);
    YAML::Node value(const std::string& key); // undefined node if absent
    YAML::Node requireValue(const std::string& key, const std::string& expected);

    template <class T> bool get(const std::string& key, T& out, const Range& range = Range::any());
    template <class T>
    void require(const std::string& key, T& out, const Range& range = Range::any());

    // A name of `names` (core/base/EnumNames.hpp), allowed in their order.
    template <class E, std::size_t N>
    bool getEnum(const std::string& key, E& out, const EnumName<E> (&names)[N]);
    template <class E, std::size_t N>
    void requireEnum(const std::string& key, E& out, const EnumName<E> (&names)[N]);

    // A list of `dimension` entries (x, y[, z]). In 2D a third entry is also
    // accepted: it must equal `zIn2d` unless `ignoreZIn2d`; out[2] = zIn2d in 2D.
    template <class T>
    bool getVector(const std::string& key, std::array<T, 3>& out, int dimension, T zIn2d,
                   const Range& range = Range::any(), bool ignoreZIn2d = false);
    template <class T>
    void requireVector(const std::string& key, std::array<T, 3>& out, int dimension, T zIn2d,
                       const Range& range = Range::any(), bool ignoreZIn2d = false);

    // Nested maps.
    std::optional<NodeReader> section(const std::string& key);
    NodeReader requireSection(const std::string& key);

    // Errors located at the value of `key` (at its key when the value is
    // empty), or at this map.
    [[noreturn]] void fail(const std::string& key, const std::string& message) const;
    [[noreturn]] void failHere(const std::string& message) const;
    YAML::Mark markOf(const std::string& key) const;
    YAML::Mark mark() const;

    // Rejects every key that was not asked for.
    void finish() const;

private:
    struct Entry {
        std::string key;
        YAML::Node keyNode;
        YAML::Node value;
    };
    const Entry* find(const std::string& key) const;
    void markAsked(const std::string& key);
    [[noreturn]] void failUnknown(const Entry& entry) const;
    [[noreturn]] void failMissing(const std::string& key, const std::string& expected) const;

    template <class T>
    T convert(const YAML::Node& node, const std::string& path, const Range& range) const;
    template <class T> static std::string expectedText(const Range& range);
    template <class T> static std::string typeName();
    template <class T> static std::string valueText(const T& value);
    void record(const std::string& key, std::string type, std::string defaultValue,
                std::string allowed, bool required);

    const YamlSource* m_source;
    YAML::Node m_node;
    std::string m_path;
    YAML::Mark m_keyMark;
    std::vector<Entry> m_entries;
    std::vector<std::string> m_asked;
    SchemaRecorder* m_recorder = nullptr;
    std::string m_onlyWhen;
};

// ---- template implementations ----------------------------------------------

template <class T> std::string NodeReader::expectedText(const Range& range) {
    std::string suffix = range.unbounded() ? "" : " " + range.describe();
    if constexpr (std::is_same_v<T, double>) {
        return "expected a number" + suffix;
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long long>) {
        return "expected an integer" + suffix;
    } else if constexpr (std::is_same_v<T, bool>) {
        return "expected true or false";
    } else if constexpr (std::is_same_v<T, std::string>) {
        return "expected a string";
    } else {
        return "expected a list of strings";
    }
}

template <class T> std::string NodeReader::typeName() {
    if constexpr (std::is_same_v<T, double>) {
        return "number";
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long long>) {
        return "integer";
    } else if constexpr (std::is_same_v<T, bool>) {
        return "true or false";
    } else if constexpr (std::is_same_v<T, std::string>) {
        return "string";
    } else {
        return "list of strings";
    }
}

template <class T> std::string NodeReader::valueText(const T& value) {
    if constexpr (std::is_same_v<T, double>) {
        return formatNumber(value);
    } else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long long>) {
        return std::to_string(value);
    } else if constexpr (std::is_same_v<T, bool>) {
        return value ? "true" : "false";
    } else if constexpr (std::is_same_v<T, std::string>) {
        return value.empty() ? "\"\"" : value;
    } else {
        return "[" + joinNames(value) + "]";
    }
}

template <class T>
T NodeReader::convert(const YAML::Node& node, const std::string& path, const Range& range) const {
    if constexpr (std::is_same_v<T, double>) {
        return readNumber(*m_source, node, path, range);
    } else if constexpr (std::is_same_v<T, long long>) {
        return readInteger(*m_source, node, path, range);
    } else if constexpr (std::is_same_v<T, int>) {
        long long v = readInteger(*m_source, node, path, range);
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
            m_source->fail(node, path,
                           node.Scalar() + " is out of range; must fit in a 32-bit integer");
        }
        return static_cast<int>(v);
    } else if constexpr (std::is_same_v<T, bool>) {
        return readBool(*m_source, node, path);
    } else if constexpr (std::is_same_v<T, std::string>) {
        return readString(*m_source, node, path);
    } else {
        static_assert(std::is_same_v<T, std::vector<std::string>>, "unsupported type");
        if (!node.IsSequence()) {
            m_source->fail(node, path,
                           "got " + describeNode(node) + "; expected a list of strings");
        }
        std::vector<std::string> out;
        for (std::size_t i = 0; i < node.size(); ++i) {
            out.push_back(readString(*m_source, node[i], path + "." + std::to_string(i)));
        }
        return out;
    }
}

template <class T> bool NodeReader::get(const std::string& key, T& out, const Range& range) {
    if (recording()) {
        std::string defaultText = valueText(out);
        if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
            if (!range.contains(static_cast<double>(out))) {
                defaultText.clear(); // a placeholder for "not given", not a value
            }
        }
        record(key, typeName<T>(), defaultText, range.unbounded() ? "" : range.describe(), false);
        return false;
    }
    markAsked(key);
    const Entry* e = find(key);
    if (e == nullptr) {
        return false;
    }
    // An empty value is located at its key: yaml-cpp marks it at the next token.
    YAML::Node at = e->value;
    if (at.IsNull()) {
        m_source->fail(e->keyNode.Mark(), pathOf(key), "got nothing; " + expectedText<T>(range));
    }
    out = convert<T>(at, pathOf(key), range);
    return true;
}

template <class T> void NodeReader::require(const std::string& key, T& out, const Range& range) {
    if (recording()) {
        record(key, typeName<T>(), "", range.unbounded() ? "" : range.describe(), true);
        return;
    }
    if (!get(key, out, range)) {
        failMissing(key, expectedText<T>(range));
    }
}

template <class E, std::size_t N>
bool NodeReader::getEnum(const std::string& key, E& out, const EnumName<E> (&names)[N]) {
    if (recording()) {
        std::string current; // none when `out` has no name (a placeholder default)
        for (const EnumName<E>& n : names) {
            if (n.value == out) {
                current = n.name;
            }
        }
        record(key, "name", current, joinedEnumNames(names), false);
        return false;
    }
    std::string text;
    if (!get(key, text)) {
        return false;
    }
    if (const std::optional<E> value = enumValue(names, text)) {
        out = *value;
        return true;
    }
    std::string hint = suggest(text, enumNameList(names));
    fail(key, "unknown value '" + text + "'" +
                  (hint.empty() ? "" : " (did you mean '" + hint + "'?)") +
                  "; allowed: " + joinedEnumNames(names));
}

template <class E, std::size_t N>
void NodeReader::requireEnum(const std::string& key, E& out, const EnumName<E> (&names)[N]) {
    if (recording()) {
        record(key, "name", "", joinedEnumNames(names), true);
        return;
    }
    if (!getEnum(key, out, names)) {
        failMissing(key, "allowed: " + joinedEnumNames(names));
    }
}

template <class T>
bool NodeReader::getVector(const std::string& key, std::array<T, 3>& out, int dimension, T zIn2d,
                           const Range& range, bool ignoreZIn2d) {
    const char* noun = std::is_same_v<T, double> ? "numbers" : "integers";
    if (recording()) {
        // All three entries: a 2D case gives the first two.
        const std::string defaults =
            "[" + valueText(out[0]) + ", " + valueText(out[1]) + ", " + valueText(out[2]) + "]";
        record(key, std::string("list of 2 or 3 ") + noun, defaults,
               range.unbounded() ? "" : range.describe(), false);
        return false;
    }
    markAsked(key);
    const Entry* e = find(key);
    if (e == nullptr) {
        if (dimension == 2) {
            out[2] = zIn2d;
        }
        return false;
    }
    std::string expected = "expected a list of " + std::to_string(dimension) + " " + noun;
    if (!range.unbounded()) {
        expected += " " + range.describe();
    }
    if (dimension == 2) {
        expected += ignoreZIn2d ? " (dimension is 2; a third, z, entry is ignored)"
                                : " (dimension is 2; a third, z, entry must be " +
                                      formatNumber(static_cast<double>(zIn2d)) + ")";
    } else {
        expected += " (dimension is 3)";
    }
    const YAML::Node& v = e->value;
    if (v.IsNull()) {
        m_source->fail(e->keyNode.Mark(), pathOf(key), "got nothing; " + expected);
    }
    if (!v.IsSequence()) {
        m_source->fail(v, pathOf(key), "got " + describeNode(v) + "; " + expected);
    }
    std::size_t n = v.size();
    bool lengthOk = n == static_cast<std::size_t>(dimension) || (dimension == 2 && n == 3);
    if (!lengthOk) {
        m_source->fail(v, pathOf(key), "got " + describeNode(v) + "; " + expected);
    }
    for (std::size_t i = 0; i < n; ++i) {
        std::string itemPath = pathOf(key) + "." + std::to_string(i);
        if (i == 2 && dimension == 2) {
            // Still a number, so a typo is not silently accepted.
            T z = convert<T>(v[i], itemPath, Range::any());
            if (!ignoreZIn2d && z != zIn2d) {
                m_source->fail(v[i], itemPath,
                               "z entry is " + formatNumber(static_cast<double>(z)) +
                                   "; it must be " + formatNumber(static_cast<double>(zIn2d)) +
                                   " when dimension is 2");
            }
            continue;
        }
        out[i] = convert<T>(v[i], itemPath, range);
    }
    if (dimension == 2) {
        out[2] = zIn2d;
    }
    return true;
}

template <class T>
void NodeReader::requireVector(const std::string& key, std::array<T, 3>& out, int dimension,
                               T zIn2d, const Range& range, bool ignoreZIn2d) {
    if (recording()) {
        const char* noun = std::is_same_v<T, double> ? "numbers" : "integers";
        record(key, std::string("list of 2 or 3 ") + noun, "",
               range.unbounded() ? "" : range.describe(), true);
        return;
    }
    if (!getVector(key, out, dimension, zIn2d, range, ignoreZIn2d)) {
        failMissing(key, "expected a list of " + std::to_string(dimension) + " numbers");
    }
}

} // namespace cubefsi
