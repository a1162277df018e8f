#include "io/RunRecord.hpp"

#include "core/base/Version.hpp"
#include "io/TextFile.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

namespace cubefsi {

namespace {

// A JSON string literal (RFC 8259: quote, backslash and control characters
// escaped; everything else, UTF-8 included, passes through).
std::string quoted(const std::string& text) {
    std::string s = "\"";
    for (const char c : text) {
        switch (c) {
        case '"':
            s += "\\\"";
            break;
        case '\\':
            s += "\\\\";
            break;
        case '\n':
            s += "\\n";
            break;
        case '\r':
            s += "\\r";
            break;
        case '\t':
            s += "\\t";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char escaped[8];
                std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
                s += escaped;
            } else {
                s += c;
            }
        }
    }
    return s + "\"";
}

// Round-trip precision; JSON has no NaN or infinity, so those become null.
std::string number(double value) {
    if (!std::isfinite(value)) {
        return "null";
    }
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", value);
    return text;
}

std::string number(long long value) {
    return std::to_string(value);
}

// `"name": value` with the indentation of one object level.
std::string member(const std::string& name, const std::string& json, bool last = false) {
    return "  " + quoted(name) + ": " + json + (last ? "\n" : ",\n");
}

std::string spread(const RankSpread& s) {
    return "{\"name\": " + quoted(s.name) + ", \"max\": " + number(s.max) +
           ", \"mean\": " + number(s.mean) + "}";
}

} // namespace

std::string runJson(const RunRecord& run) {
    std::string s = "{\n";
    s += member("case_name", quoted(run.caseName));
    s += member("case_file", quoted(run.caseSource));
    s += member("cubefsi_version", quoted(cubefsiVersion()));
    s += member("ranks", number(static_cast<long long>(run.ranks)));
    s += member("start_step", number(run.startStep));
    s += member("end_step", number(run.endStep));
    s += member("end_time", number(run.endTime));
    s += member("wall_seconds", number(run.wallSeconds));
    s += member("status", quoted(run.status));
    s += member("reason", quoted(run.reason));
    s += member("exit_status", number(static_cast<long long>(run.exitCode)));
    s += member("restart_from", run.restartFrom.empty() ? "null" : quoted(run.restartFrom));
    s += member("case_yaml", quoted(run.caseYaml), true);
    return s + "}\n";
}

std::string timingJson(const TimingRecord& timing, int ranks) {
    std::string stages = "[";
    for (std::size_t i = 0; i < timing.stages.size(); ++i) {
        const StageSeconds& st = timing.stages[i];
        stages += std::string(i == 0 ? "\n" : ",\n") + "    {\"id\": " + quoted(st.id) +
                  ", \"name\": " + quoted(st.name) + ", \"seconds_max\": " + number(st.max) +
                  ", \"seconds_mean\": " + number(st.mean);
        if (st.calls >= 0) {
            stages += ", \"calls\": " + number(st.calls);
        }
        stages += "}";
    }
    stages += timing.stages.empty() ? "]" : "\n  ]";
    std::string communication = "[";
    for (std::size_t i = 0; i < timing.communicationPerStep.size(); ++i) {
        communication +=
            std::string(i == 0 ? "\n    " : ",\n    ") + spread(timing.communicationPerStep[i]);
    }
    communication += timing.communicationPerStep.empty() ? "]" : "\n  ]";
    std::string s = "{\n";
    s += member("ranks", number(static_cast<long long>(ranks)));
    s += member("stages", stages);
    s += member("loop_seconds_max", number(timing.loopSeconds.max));
    s += member("loop_seconds_mean", number(timing.loopSeconds.mean));
    s += member("rebalances", number(timing.rebalances));
    s += member("largest_particle_imbalance", number(timing.largestParticleImbalance));
    s += member("peak_resident_mib_max", number(timing.peakResidentMiB.max));
    s += member("peak_resident_mib_mean", number(timing.peakResidentMiB.mean));
    s += member("halo_seconds_max", number(timing.haloSecondsMax));
    s += member("halo_seconds_mean", number(timing.haloSecondsMean));
    s += member("communication_per_step", communication, true);
    return s + "}\n";
}

std::string writeRunRecord(const std::string& directory, const RunRecord& run,
                           const TimingRecord& timing, const Comm& comm) {
    std::string problem;
    if (comm.isRoot()) {
        const std::filesystem::path dir(directory);
        problem = replaceTextFile((dir / "run.json").string(), runJson(run));
        if (problem.empty()) {
            problem =
                replaceTextFile((dir / "timing.json").string(), timingJson(timing, run.ranks));
        }
    }
    comm.broadcast(problem);
    return problem;
}

} // namespace cubefsi
