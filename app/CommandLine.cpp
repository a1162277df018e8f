#include "app/CommandLine.hpp"

#include "core/base/Error.hpp"

#include <cstdlib>
#include <string>

namespace cubefsi {

const char* usageText() {
    return "usage: cubefsi CASE.yaml [options]\n"
           "  --set key.path=value   override a case-file entry (repeatable), e.g. --set "
           "fluid.viscosity=0.01\n"
           "  --dry-run[=RANKS]      validate the case, print the decomposition for this run's "
           "ranks\n"
           "                         (or for RANKS ranks), and exit\n"
           "  --restart FILE|latest  continue from a checkpoint\n"
           "  --quiet                no progress lines (batch logs)\n"
           "  --print-output-directory  print the case's output directory and exit (for scripts)\n"
           "  --case-reference       print the reference of every case-file key (Markdown) and "
           "exit\n"
           "  --version, --help\n"
           "exit status: 0 ok, 2 bad input, 3 numerical failure, 4 I/O failure\n";
}

namespace {
int parseRanks(const std::string& text) {
    char* end = nullptr;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || v < 1 || v > 1000000) {
        throw InputError("--dry-run=" + text + ": expected a positive number of ranks");
    }
    return static_cast<int>(v);
}
} // namespace

CommandLine parseCommandLine(int argc, char** argv) {
    CommandLine cl;
    for (int n = 1; n < argc; ++n) {
        const std::string arg = argv[n];
        auto value = [&](const std::string& option) -> std::string {
            if (n + 1 >= argc) {
                throw InputError(option + ": missing value");
            }
            return argv[++n];
        };
        if (arg == "--help" || arg == "-h") {
            cl.help = true;
        } else if (arg == "--version") {
            cl.version = true;
        } else if (arg == "--case-reference") {
            cl.caseReference = true;
        } else if (arg == "--print-output-directory") {
            cl.printOutputDirectory = true;
        } else if (arg == "--quiet" || arg == "-q") {
            cl.quiet = true;
        } else if (arg == "--dry-run") {
            cl.dryRun = true;
        } else if (arg.rfind("--dry-run=", 0) == 0) {
            cl.dryRun = true;
            cl.dryRunRanks = parseRanks(arg.substr(10));
        } else if (arg == "--set") {
            cl.overrides.push_back(parseOverride(value(arg)));
        } else if (arg.rfind("--set=", 0) == 0) {
            cl.overrides.push_back(parseOverride(arg.substr(6)));
        } else if (arg == "--restart") {
            cl.restart = value(arg);
        } else if (arg.rfind("--restart=", 0) == 0) {
            cl.restart = arg.substr(10);
        } else if (!arg.empty() && arg[0] == '-') {
            throw InputError("unknown option '" + arg + "'\n" + usageText());
        } else if (cl.casePath.empty()) {
            cl.casePath = arg;
        } else {
            throw InputError("more than one case file given ('" + cl.casePath + "' and '" + arg +
                             "')");
        }
    }
    if (cl.casePath.empty() && !cl.help && !cl.version && !cl.caseReference) {
        throw InputError(std::string("no case file given\n") + usageText());
    }
    return cl;
}

} // namespace cubefsi
