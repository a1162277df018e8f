// findYamlTextProblem: tabs in indentation and alias bombs are found, with
// their line, without flagging legal YAML (tabs inside flow lists and block
// scalars, a few aliases), and parseCase reports them located.
#include "core/base/Error.hpp"
#include "io/CaseConfig.hpp"
#include "io/CaseReader.hpp"

#include <catch2/catch.hpp>

#include <string>

using namespace cubefsi;

namespace {

// Nine levels of nine aliases: 9^9 nodes in under 400 bytes.
std::string aliasBomb() {
    std::string text = "a0: &a0 [x,x,x,x,x,x,x,x,x]\n";
    for (int level = 1; level <= 8; ++level) {
        const std::string previous = "*a" + std::to_string(level - 1);
        text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
        for (int i = 0; i < 9; ++i) {
            text += previous + (i < 8 ? "," : "]\n");
        }
    }
    return text;
}

std::string messageOf(const std::string& text) {
    try {
        parseCase(text, "case.yaml");
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST_CASE("a tab in the indentation is named with its line") {
    const auto p = findYamlTextProblem("time:\n  dt: 0.1\n\tend: 1\n");
    REQUIRE(p);
    CHECK(p->mark.line == 2);
    CHECK(p->message == "tab character in indentation; YAML allows only spaces");
    CHECK(messageOf("time:\n\tend: 1\n").find("case.yaml:2:1: tab character in indentation") == 0);
    // A tab-indented comment fails to parse too.
    CHECK(findYamlTextProblem("a: 1\n\t# note\nb: 2\n"));
}

TEST_CASE("legal tabs and valid text are not problems") {
    CHECK_FALSE(findYamlTextProblem("a: [1,\n\t2]\n"));     // inside a flow list
    CHECK_FALSE(findYamlTextProblem("a: |\n  x\n  \ty\n")); // content of a block scalar
    CHECK_FALSE(findYamlTextProblem("a:\tb\n"));            // separation inside a line
    CHECK_FALSE(findYamlTextProblem(""));
    // A syntax error without a tab is left to the caller's parse.
    CHECK_FALSE(findYamlTextProblem("a: [1, 2\n"));
}

TEST_CASE("aliases: a few are fine, a bomb is refused at the alias that passes the bound") {
    CHECK_FALSE(findYamlTextProblem("m: &m {shear_modulus: 1, density: 2}\nb: [*m, *m, *m]\n"));
    CHECK_FALSE(findYamlTextProblem("a: &a [*a]\n")); // a recursive alias counts once
    const auto p = findYamlTextProblem(aliasBomb());
    REQUIRE(p);
    CHECK(p->mark.line == 4); // level 4 passes 10000 repeated nodes
    CHECK(p->message.find("YAML aliases here repeat more than 10000 nodes") == 0);
    CHECK(messageOf(aliasBomb()).find("case.yaml:5:") == 0);
}

TEST_CASE("--set values are checked the same way") {
    std::string flow = aliasBomb(); // as one flow map: {a0: ..., a1: ..., ...}
    flow.pop_back();
    for (char& c : flow) {
        c = c == '\n' ? ',' : c;
    }
    try {
        parseOverride("fluid={" + flow + "}");
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("YAML aliases here repeat more than") !=
              std::string::npos);
    }
    try {
        parseOverride("fluid=\n  density: 1\n\tviscosity: 0.1");
        FAIL("no error");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("line 3 of the value: tab character in indentation") !=
              std::string::npos);
    }
}
