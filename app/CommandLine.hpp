// CommandLine: the options of the cubefsi executable.
//   cubefsi CASE.yaml [--set key.path=value]... [--dry-run[=RANKS]] [--quiet]
//                     [--restart FILE.h5|latest] [--help] [--version]
//   cubefsi --case-reference
// parseCommandLine throws InputError for unknown options or a missing case file.
#pragma once

#include "io/CaseConfig.hpp"

#include <string>
#include <vector>

namespace cubefsi {

struct CommandLine {
    std::string casePath;
    std::vector<Override> overrides;
    bool dryRun = false;
    int dryRunRanks = 0; // 0 = the ranks of this run
    bool quiet = false;
    std::string restart;
    bool help = false;
    bool version = false;
    bool printOutputDirectory = false; // print output.directory of the case and exit
    bool caseReference = false;        // print docs/case-reference.md (every case key) and exit
};

CommandLine parseCommandLine(int argc, char** argv);
const char* usageText();

} // namespace cubefsi
