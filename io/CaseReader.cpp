#include "io/CaseReader.hpp"

#include "core/base/Error.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <sstream>
#include <system_error>

namespace cubefsi {

// ---- YamlSource -------------------------------------------------------------

std::string YamlSource::where(const YAML::Mark& mark, const std::string& path) const {
    std::string out = m_name;
    if (mark.is_null()) {
        // Only nodes inserted by a --set override lack a mark.
        out += ": --set";
        if (!path.empty()) {
            out += " " + path;
        }
        return out + ": ";
    }
    out += ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
    if (!path.empty()) {
        out += path + ": ";
    }
    return out;
}

void YamlSource::fail(const YAML::Mark& mark, const std::string& path,
                      const std::string& message) const {
    throw InputError(where(mark, path) + message);
}

void YamlSource::fail(const YAML::Node& at, const std::string& path,
                      const std::string& message) const {
    fail(at.Mark(), path, message);
}

// ---- Range ------------------------------------------------------------------

bool Range::contains(double v) const {
    if (lo && (loOpen ? !(v > *lo) : !(v >= *lo))) {
        return false;
    }
    if (hi && (hiOpen ? !(v < *hi) : !(v <= *hi))) {
        return false;
    }
    return true;
}

std::string Range::describe() const {
    if (lo && hi) {
        return std::string("in ") + (loOpen ? "(" : "[") + formatNumber(*lo) + ", " +
               formatNumber(*hi) + (hiOpen ? ")" : "]");
    }
    if (lo) {
        return (loOpen ? "> " : ">= ") + formatNumber(*lo);
    }
    if (hi) {
        return (hiOpen ? "< " : "<= ") + formatNumber(*hi);
    }
    return "any value";
}

// ---- helpers ----------------------------------------------------------------

std::string formatNumber(double value) {
    char buf[64];
    auto res = std::to_chars(buf, buf + sizeof(buf), value);
    return std::string(buf, res.ptr);
}

namespace {

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
    return s;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) {
        prev[j] = j;
    }
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

// A scalar written in quotes is a string even if it looks like a number, so
// `viscosity: "0.1"` is rejected rather than silently converted.
bool isQuoted(const YAML::Node& node) {
    return node.Tag() == "!";
}

std::string scalarText(const YAML::Node& node) {
    return node.IsScalar() ? node.Scalar() : std::string();
}

} // namespace

std::string suggest(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string w = lower(word);
    std::string best;
    std::size_t bestScore = 100;
    for (const std::string& c : candidates) {
        const std::string lc = lower(c);
        std::size_t score = 100;
        if (lc == w) {
            score = 0;
        } else {
            // Short words are close to everything at distance 2, so allow only 1.
            std::size_t limit = std::min(w.size(), lc.size()) <= 3 ? 1 : 2;
            std::size_t d = editDistance(w, lc);
            if (d <= limit) {
                score = d;
            } else {
                const std::string& shorter = w.size() < lc.size() ? w : lc;
                const std::string& longer = w.size() < lc.size() ? lc : w;
                if (shorter.size() >= 3 && longer.compare(0, shorter.size(), shorter) == 0) {
                    score = 3;
                }
            }
        }
        if (score < bestScore) {
            bestScore = score;
            best = c;
        }
    }
    return best;
}

std::string joinNames(const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        out += (i == 0 ? "" : ", ") + names[i];
    }
    return out;
}

std::string describeNode(const YAML::Node& node) {
    switch (node.Type()) {
    case YAML::NodeType::Scalar:
        return (isQuoted(node) ? "the quoted string '" : "'") + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
        return "a list of " + std::to_string(node.size()) +
               (node.size() == 1 ? " entry" : " entries");
    case YAML::NodeType::Map:
        return "a map";
    default:
        return "nothing";
    }
}

double readNumber(const YamlSource& src, const YAML::Node& node, const std::string& path,
                  const Range& range) {
    std::string suffix = range.unbounded() ? "" : " " + range.describe();
    if (!node.IsScalar() || isQuoted(node)) {
        src.fail(node, path, "got " + describeNode(node) + "; expected a number" + suffix);
    }
    std::string text = scalarText(node);
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (first != last && *first == '+') {
        ++first;
    }
    double value = 0.0;
    auto res = std::from_chars(first, last, value);
    if (first == last || res.ec != std::errc() || res.ptr != last || !std::isfinite(value)) {
        src.fail(node, path, "got '" + text + "'; expected a number" + suffix);
    }
    if (!range.contains(value)) {
        src.fail(node, path, text + " is out of range; must be " + range.describe());
    }
    // -0 would be emitted as "-0"; it means 0.
    return value == 0.0 ? 0.0 : value;
}

long long readInteger(const YamlSource& src, const YAML::Node& node, const std::string& path,
                      const Range& range) {
    std::string suffix = range.unbounded() ? "" : " " + range.describe();
    if (!node.IsScalar() || isQuoted(node)) {
        src.fail(node, path, "got " + describeNode(node) + "; expected an integer" + suffix);
    }
    std::string text = scalarText(node);
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (first != last && *first == '+') {
        ++first;
    }
    long long value = 0;
    auto res = std::from_chars(first, last, value);
    if (first == last || res.ptr != last || res.ec == std::errc::invalid_argument) {
        src.fail(node, path, "got '" + text + "'; expected an integer" + suffix);
    }
    if (res.ec == std::errc::result_out_of_range) {
        src.fail(node, path,
                 text + " is out of range; must be " +
                     (range.unbounded() ? std::string("a 64-bit integer") : range.describe()));
    }
    if (!range.contains(static_cast<double>(value))) {
        src.fail(node, path, text + " is out of range; must be " + range.describe());
    }
    return value;
}

bool readBool(const YamlSource& src, const YAML::Node& node, const std::string& path) {
    if (node.IsScalar() && !isQuoted(node)) {
        const std::string& t = node.Scalar();
        if (t == "true" || t == "True" || t == "TRUE") {
            return true;
        }
        if (t == "false" || t == "False" || t == "FALSE") {
            return false;
        }
    }
    src.fail(node, path, "got " + describeNode(node) + "; expected true or false");
}

std::string readString(const YamlSource& src, const YAML::Node& node, const std::string& path) {
    if (!node.IsScalar()) {
        src.fail(node, path, "got " + describeNode(node) + "; expected a string");
    }
    return node.Scalar();
}

namespace {

// Counts the nodes that aliases repeat, from the parser's events (nothing is
// expanded), and stops the parse at the alias that passes the bound.
class AliasCounter : public YAML::EventHandler {
public:
    struct TooMany {
        YAML::Mark mark;
    };

    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t anchor) override { leaf(anchor); }
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                  const std::string&) override {
        leaf(anchor);
    }
    void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        // An alias of a collection still open (a recursive alias) counts 1.
        const auto known = m_size.find(anchor);
        const long long nodes = known != m_size.end() ? known->second : 1;
        m_aliased += nodes;
        if (m_aliased > kMaxAliasedNodes) {
            throw TooMany{mark};
        }
        add(nodes);
    }
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                         YAML::EmitterStyle::value) override {
        open(anchor);
    }
    void OnSequenceEnd() override { close(); }
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t anchor,
                    YAML::EmitterStyle::value) override {
        open(anchor);
    }
    void OnMapEnd() override { close(); }

private:
    struct Open {
        YAML::anchor_t anchor;
        long long nodes; // this collection and everything in it so far
    };
    void add(long long nodes) {
        if (!m_open.empty()) {
            m_open.back().nodes += nodes;
        }
    }
    void leaf(YAML::anchor_t anchor) {
        if (anchor != YAML::NullAnchor) {
            m_size[anchor] = 1;
        }
        add(1);
    }
    void open(YAML::anchor_t anchor) { m_open.push_back({anchor, 1}); }
    void close() {
        const Open done = m_open.back();
        m_open.pop_back();
        if (done.anchor != YAML::NullAnchor) {
            m_size[done.anchor] = done.nodes;
        }
        add(done.nodes);
    }

    std::vector<Open> m_open;
    std::map<YAML::anchor_t, long long> m_size; // nodes of each anchored node, aliases expanded
    long long m_aliased = 0;
};

// The first line up to `lastLine` (0-based) whose indentation holds a tab.
std::optional<YAML::Mark> tabInIndentation(const std::string& text, int lastLine) {
    int line = 0;
    std::size_t start = 0;
    while (start <= text.size() && line <= lastLine) {
        std::size_t end = text.find('\n', start);
        if (end == std::string::npos) {
            end = text.size();
        }
        const std::size_t content = text.find_first_not_of(" \t", start);
        const std::size_t tab = text.find('\t', start);
        if (tab < end && tab < content && content < end && text[content] != '\r') {
            YAML::Mark mark;
            mark.line = line;
            mark.column = static_cast<int>(tab - start);
            return mark;
        }
        start = end + 1;
        ++line;
    }
    return std::nullopt;
}

} // namespace

std::optional<YamlTextProblem> findYamlTextProblem(const std::string& text) {
    std::istringstream in(text);
    AliasCounter counter;
    try {
        YAML::Parser parser(in);
        while (parser.HandleNextDocument(counter)) {
        }
    } catch (const AliasCounter::TooMany& e) {
        return YamlTextProblem{
            e.mark, "YAML aliases here repeat more than " + std::to_string(kMaxAliasedNodes) +
                        " nodes in all; a case needs far fewer: write the values out"};
    } catch (const YAML::Exception& e) {
        // The caller's own parse reports the syntax error, unless a tab in
        // the indentation up to the error's line explains it better.
        if (const std::optional<YAML::Mark> tab = tabInIndentation(text, e.mark.line)) {
            return YamlTextProblem{*tab, "tab character in indentation; YAML allows only spaces"};
        }
    }
    return std::nullopt;
}

YAML::Node copyWithoutMarks(const YAML::Node& node) {
    switch (node.Type()) {
    case YAML::NodeType::Scalar: {
        YAML::Node out(node.Scalar());
        out.SetTag(node.Tag()); // keeps quoted strings distinguishable from numbers
        return out;
    }
    case YAML::NodeType::Sequence: {
        YAML::Node out(YAML::NodeType::Sequence);
        for (const YAML::Node& item : node) {
            out.push_back(copyWithoutMarks(item));
        }
        return out;
    }
    case YAML::NodeType::Map: {
        YAML::Node out(YAML::NodeType::Map);
        for (auto it = node.begin(); it != node.end(); ++it) {
            // force_insert keeps duplicate keys, so the reader can report them.
            out.force_insert(copyWithoutMarks(it->first), copyWithoutMarks(it->second));
        }
        return out;
    }
    default:
        return YAML::Node(YAML::NodeType::Null);
    }
}

// ---- SchemaRecorder ---------------------------------------------------------

void SchemaRecorder::add(SchemaKey key) {
    for (SchemaKey& known : m_keys) {
        if (known.path == key.path) {
            // The same key in another variant: taken by both, or by all.
            if (known.onlyWhen.empty() || key.onlyWhen.empty()) {
                known.onlyWhen.clear();
            } else {
                const std::size_t is = key.onlyWhen.find(" is ");
                known.onlyWhen += ", " + key.onlyWhen.substr(is + 4);
            }
            return;
        }
    }
    m_keys.push_back(std::move(key));
}

SchemaKey& SchemaRecorder::recorded(const std::string& path) {
    for (SchemaKey& known : m_keys) {
        if (known.path == path) {
            return known;
        }
    }
    throw InternalError("SchemaRecorder: no key " + path + " was recorded");
}

void SchemaRecorder::setAllowed(const std::string& path, const std::string& allowed) {
    recorded(path).allowed = allowed;
}

void SchemaRecorder::setDefault(const std::string& path, const std::string& defaultValue) {
    recorded(path).defaultValue = defaultValue;
}

// ---- NodeReader -------------------------------------------------------------

NodeReader::NodeReader(SchemaRecorder& recorder, const YamlSource& source, std::string path)
    : m_source(&source), m_path(std::move(path)), m_recorder(&recorder) {}

void NodeReader::record(const std::string& key, std::string type, std::string defaultValue,
                        std::string allowed, bool required) {
    m_recorder->add(SchemaKey{pathOf(key), std::move(type), std::move(defaultValue),
                              std::move(allowed), required, m_onlyWhen});
}

void NodeReader::recordAllowed(const std::string& key, const std::string& allowed) {
    if (recording()) {
        m_recorder->setAllowed(pathOf(key), allowed);
    }
}

void NodeReader::recordDefault(const std::string& key, const std::string& defaultValue) {
    if (recording()) {
        m_recorder->setDefault(pathOf(key), defaultValue);
    }
}

NodeReader NodeReader::recordPlaceholder(const std::string& name, const std::string& type,
                                         const std::string& allowed) {
    if (!recording()) {
        throw InternalError("NodeReader::recordPlaceholder(" + pathOf(name) +
                            ") outside recording mode");
    }
    record(name, type, "", allowed, false);
    return NodeReader(*m_recorder, *m_source, pathOf(name));
}

void NodeReader::recordOnlyWhen(const std::string& key, const std::string& value) {
    if (!recording()) {
        throw InternalError("NodeReader::recordOnlyWhen(" + pathOf(key) +
                            ") outside recording mode");
    }
    m_onlyWhen = key + " is " + value;
}

NodeReader::NodeReader(const YamlSource& source, const YAML::Node& node, std::string path,
                       const YAML::Mark& keyMark)
    : m_source(&source), m_path(std::move(path)), m_keyMark(keyMark) {
    m_node.reset(node);
    if (!node.IsDefined() || node.IsNull()) {
        return;
    }
    if (!node.IsMap()) {
        m_source->fail(node, m_path, "got " + describeNode(node) + "; expected a map of keys");
    }
    for (auto it = node.begin(); it != node.end(); ++it) {
        YAML::Node k;
        k.reset(it->first);
        YAML::Node v;
        v.reset(it->second);
        if (!k.IsScalar()) {
            m_source->fail(k, m_path, "got " + describeNode(k) + " as a key; keys must be names");
        }
        std::string key = k.Scalar();
        if (const Entry* prev = find(key)) {
            std::string first = prev->keyNode.Mark().is_null()
                                    ? std::string("by --set")
                                    : "at line " + std::to_string(prev->keyNode.Mark().line + 1);
            m_source->fail(k, pathOf(key),
                           "duplicate key (first given " + first + "); give each key once");
        }
        m_entries.push_back({key, k, v});
    }
}

std::string NodeReader::pathOf(const std::string& key) const {
    return m_path.empty() ? key : m_path + "." + key;
}

const NodeReader::Entry* NodeReader::find(const std::string& key) const {
    for (const Entry& e : m_entries) {
        if (e.key == key) {
            return &e;
        }
    }
    return nullptr;
}

void NodeReader::markAsked(const std::string& key) {
    if (std::find(m_asked.begin(), m_asked.end(), key) == m_asked.end()) {
        m_asked.push_back(key);
    }
}

bool NodeReader::has(const std::string& key) {
    if (recording()) {
        return false;
    }
    markAsked(key);
    return find(key) != nullptr;
}

YAML::Node NodeReader::value(const std::string& key) {
    if (recording()) {
        return YAML::Node(YAML::NodeType::Undefined);
    }
    markAsked(key);
    const Entry* e = find(key);
    return e != nullptr ? e->value : YAML::Node(YAML::NodeType::Undefined);
}

YAML::Node NodeReader::requireValue(const std::string& key, const std::string& expected) {
    if (recording()) {
        const std::string prefix = "expected ";
        record(key, expected.rfind(prefix, 0) == 0 ? expected.substr(prefix.size()) : expected, "",
               "", true);
        return YAML::Node(YAML::NodeType::Undefined);
    }
    markAsked(key);
    const Entry* e = find(key);
    if (e == nullptr) {
        failMissing(key, expected);
    }
    return e->value;
}

std::optional<NodeReader> NodeReader::section(const std::string& key) {
    if (recording()) {
        record(key, "map", "", "", false);
        return NodeReader(*m_recorder, *m_source, pathOf(key));
    }
    markAsked(key);
    const Entry* e = find(key);
    if (e == nullptr) {
        return std::nullopt;
    }
    return NodeReader(*m_source, e->value, pathOf(key), e->keyNode.Mark());
}

NodeReader NodeReader::requireSection(const std::string& key) {
    if (recording()) {
        record(key, "map", "", "", true);
        return NodeReader(*m_recorder, *m_source, pathOf(key));
    }
    std::optional<NodeReader> s = section(key);
    if (!s) {
        failMissing(key, "expected a map");
    }
    return std::move(*s);
}

YAML::Mark NodeReader::mark() const {
    // An empty map value is marked at the following token; its key is better.
    if (!m_node.IsDefined() || m_node.IsNull() || m_node.Mark().is_null()) {
        return m_keyMark;
    }
    return m_node.Mark();
}

YAML::Mark NodeReader::markOf(const std::string& key) const {
    const Entry* e = find(key);
    if (e == nullptr) {
        return mark();
    }
    return e->value.IsNull() ? e->keyNode.Mark() : e->value.Mark();
}

void NodeReader::fail(const std::string& key, const std::string& message) const {
    m_source->fail(markOf(key), pathOf(key), message);
}

void NodeReader::failHere(const std::string& message) const {
    m_source->fail(mark(), m_path, message);
}

void NodeReader::failUnknown(const Entry& entry) const {
    std::string hint = suggest(entry.key, m_asked);
    std::string message = "unknown key";
    if (!hint.empty()) {
        message += " (did you mean '" + hint + "'?)";
    } else {
        message += "; allowed keys: " + joinNames(m_asked);
    }
    m_source->fail(entry.keyNode.Mark(), pathOf(entry.key), message);
}

void NodeReader::failMissing(const std::string& key, const std::string& expected) const {
    // A misspelt required key is reported as the misspelling, which is the
    // actual mistake, rather than as a missing key.
    for (const Entry& e : m_entries) {
        bool asked = std::find(m_asked.begin(), m_asked.end(), e.key) != m_asked.end();
        if (!asked && !suggest(e.key, {key}).empty()) {
            m_source->fail(e.keyNode.Mark(), pathOf(e.key),
                           "unknown key (did you mean '" + key + "'?)");
        }
    }
    m_source->fail(mark(), pathOf(key), "required key is missing; " + expected);
}

void NodeReader::finish() const {
    if (recording()) {
        return;
    }
    for (const Entry& e : m_entries) {
        if (std::find(m_asked.begin(), m_asked.end(), e.key) == m_asked.end()) {
            failUnknown(e);
        }
    }
}

} // namespace cubefsi
