#include "io/MonitorWriter.hpp"

#include "core/base/Error.hpp"
#include "core/fluid/WallShear.hpp"
#include "io/CaseConfig.hpp"
#include "io/Paths.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <regex>

#include <unistd.h>

namespace cubefsi {

namespace {

// What keeps a run from using its output directory, seen on rank 0; every
// rank then throws the same error.
struct DirectoryProblem {
    std::string message;
    bool io = false; // IoError (exit 4) rather than InputError (exit 2)
};

// Rank 0's problem on every rank (it travels as one string: the exit
// status's digit, then the message).
DirectoryProblem shareProblem(const Comm& comm, const DirectoryProblem& problem) {
    std::string text = problem.message.empty() ? "" : (problem.io ? "4" : "2") + problem.message;
    comm.broadcast(text);
    if (text.empty()) {
        return {};
    }
    return {text.substr(1), text[0] == '4'};
}

void throwIfAny(const DirectoryProblem& problem) {
    if (problem.message.empty()) {
        return;
    }
    if (problem.io) {
        throw IoError(problem.message);
    }
    throw InputError(problem.message);
}

// The directory exists and can be written into, or its nearest existing
// ancestor is a directory that can (so that it can be created); nothing is
// created.
DirectoryProblem usableDirectory(const std::filesystem::path& dir) {
    const std::string prefix = "output.directory: cannot create '" + dir.string() + "': ";
    std::error_code ec;
    const std::filesystem::path existing = nearestExistingPath(dir, ec);
    if (ec) {
        return {prefix + ec.message(), true};
    }
    if (!std::filesystem::is_directory(existing, ec)) {
        if (existing == dir) {
            return {"output.directory: '" + dir.string() + "' exists and is not a directory", true};
        }
        return {prefix + "'" + existing.string() + "' is not a directory", true};
    }
    if (::access(existing.c_str(), W_OK | X_OK) != 0) {
        const std::string what =
            existing == dir ? "cannot write into '" + dir.string() + "'"
                            : "cannot create '" + dir.string() + "' in '" + existing.string() + "'";
        return {"output.directory: " + what + ": " + std::strerror(errno), true};
    }
    return {};
}

DirectoryProblem outputDirectoryProblem(const CaseConfig& config, bool restart) {
    const std::filesystem::path dir(config.output.directory);
    std::error_code ec;
    if (std::filesystem::exists(dir / "monitors.csv", ec) && !config.output.overwrite && !restart) {
        return {"output.directory: '" + dir.string() +
                    "' holds the files of a previous run; choose another directory or set "
                    "output.overwrite: true (e.g. --set output.overwrite=true)",
                false};
    }
    return usableDirectory(dir);
}

// The files a run writes into its output folder (nothing else is touched):
// a new run that overwrites must not inherit the old run's checkpoints, which
// `--restart latest` would otherwise pick.
std::string removePreviousRun(const std::filesystem::path& dir) {
    const std::regex ours("(monitors\\.csv|snapshots\\.csv|fields\\.xmf|particles\\.xmf)(\\.tmp)?|"
                          "(snapshot|failure|checkpoint)_[0-9]+\\.h5(\\.tmp)?");
    std::error_code ec;
    for (const std::filesystem::path& folder : {dir, dir / "snapshots", dir / "checkpoints"}) {
        for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
            if (entry.is_regular_file() &&
                std::regex_match(entry.path().filename().string(), ours)) {
                std::error_code removed;
                if (!std::filesystem::remove(entry.path(), removed) && removed) {
                    return "output.overwrite: cannot remove '" + entry.path().string() +
                           "' of the previous run: " + removed.message();
                }
            }
        }
    }
    return "";
}

} // namespace

std::string checkOutputDirectory(const CaseConfig& config, const Comm& comm, bool restart) {
    DirectoryProblem problem;
    if (comm.isRoot()) {
        problem = outputDirectoryProblem(config, restart);
    }
    problem = shareProblem(comm, problem);
    if (!problem.io) {
        return problem.message; // a note (or nothing), the same on every rank
    }
    throw IoError(problem.message);
}

void prepareOutputDirectory(const CaseConfig& config, const Comm& comm, bool restart) {
    DirectoryProblem problem;
    if (comm.isRoot()) {
        problem = outputDirectoryProblem(config, restart);
        if (problem.message.empty() && config.output.overwrite && !restart) {
            problem = {removePreviousRun(config.output.directory), true};
        }
        std::error_code ec;
        if (problem.message.empty() &&
            !std::filesystem::create_directories(config.output.directory, ec) && ec) {
            problem = {"output.directory: cannot create '" + config.output.directory +
                           "': " + ec.message(),
                       true};
        }
    }
    throwIfAny(shareProblem(comm, problem));
}

MonitorWriter::MonitorWriter(const CaseConfig& config, const Comm& comm, long long resumeStep)
    : m_comm(comm),
      m_path((std::filesystem::path(config.output.directory) / "monitors.csv").string()),
      m_bodies(static_cast<int>(config.solids.size())), m_dim(config.domain.dimension),
      m_stressRoughness(config.monitors.stressRoughness), m_contact(config.contact.enabled) {
    std::string problem = comm.isRoot() ? open(config, resumeStep) : "";
    comm.broadcast(problem);
    if (!problem.empty()) {
        throw IoError(problem);
    }
}

std::string MonitorWriter::open(const CaseConfig& config, long long resumeStep) {
    if (resumeStep >= 0 && std::filesystem::exists(m_path)) {
        // Keep the header and the rows up to the checkpoint's step: the rows a
        // killed run wrote after its last checkpoint are written again.
        std::ifstream in(m_path);
        std::string kept, line;
        for (bool header = true; std::getline(in, line); header = false) {
            if (!header) {
                const std::size_t comma = line.find(',');
                if (comma == std::string::npos ||
                    std::atoll(line.c_str() + comma + 1) > resumeStep) {
                    break;
                }
            }
            kept += line + "\n";
        }
        in.close();
        m_out.open(m_path, std::ios::trunc);
        m_out << kept << std::setprecision(12);
        return m_out ? "" : "cannot write monitor file '" + m_path + "'";
    }
    m_out.open(m_path, std::ios::trunc);
    if (!m_out) {
        return "cannot write monitor file '" + m_path + "'";
    }
    m_out << "t,step,dt,kinetic_energy,max_div_uf,poisson_iterations";
    const char* axes = "xyz";
    for (const SolidConfig& s : config.solids) {
        for (int a = 0; a < m_dim; ++a) {
            m_out << "," << s.name << "_centroid_" << axes[a];
        }
        for (int a = 0; a < m_dim; ++a) {
            m_out << "," << s.name << "_velocity_" << axes[a];
        }
        m_out << "," << s.name << "_volume_particles," << s.name << "_volume_mesh," << s.name
              << "_detF_min," << s.name << "_detF_max," << s.name << "_max_stress," << s.name
              << "_gap_wall";
        if (m_bodies > 1) {
            m_out << "," << s.name << "_gap_bodies";
        }
        if (m_contact) {
            for (int a = 0; a < m_dim; ++a) {
                m_out << "," << s.name << "_contact_force_" << axes[a];
            }
        }
    }
    if (m_bodies > 0) {
        m_out << ",solid_volume_mesh,solid_volume_mesh_clipped,detF_min,detF_max,detF_p01,detF_p99,"
                 "max_stress"
                 ",detB_minus_1_p01,detB_minus_1_p50,detB_minus_1_p99";
        if (m_stressRoughness) {
            m_out << ",stress_roughness_interface,stress_roughness_interior";
        }
    }
    for (const WallShearComponent& c : wallShearComponents(config.boundary, m_dim)) {
        m_out << ",wall_shear_" << faceName(c.face) << "_" << axes[c.axis];
    }
    m_out << ",wall_seconds\n";
    m_out << std::setprecision(12);
    return m_out ? "" : "cannot write monitor file '" + m_path + "'";
}

void MonitorWriter::write(Simulation& simulation, const StepReport& report, double wallSeconds) {
    const SimulationState& s = simulation.state();
    const double energy = simulation.kineticEnergy();
    const double divergence = simulation.maxDivergence();
    const std::vector<double> wallShear = simulation.wallShear();
    SolidDiagnostics d;
    StressQuality quality;
    if (simulation.solid() != nullptr) {
        d = simulation.solid()->diagnostics();
        if (m_stressRoughness) {
            quality = simulation.solid()->stressQuality();
        }
    }
    int ok = 1;
    if (m_comm.isRoot()) {
        writeRow(s, report, d, quality, energy, divergence, wallShear, wallSeconds);
        ok = m_out.good() ? 1 : 0;
    }
    // Rank 0 writes; every rank learns whether it could (a full disk).
    MPI_Bcast(&ok, 1, MPI_INT, 0, m_comm.raw());
    if (!ok) {
        throw IoError("cannot write monitor file '" + m_path + "' (is the file system full?)");
    }
}

void MonitorWriter::writeRow(const SimulationState& s, const StepReport& report,
                             const SolidDiagnostics& d, const StressQuality& quality, double energy,
                             double divergence, const std::vector<double>& wallShear,
                             double wallSeconds) {
    m_out << s.time << "," << s.step << "," << report.dt << "," << energy << "," << divergence
          << "," << report.fluid.poisson.iterations;
    for (const SolidBodyDiagnostics& b : d.bodies) {
        for (int a = 0; a < m_dim; ++a) {
            m_out << "," << b.centroid[a];
        }
        for (int a = 0; a < m_dim; ++a) {
            m_out << "," << b.meanVelocity[a];
        }
        m_out << "," << b.particleVolume << "," << b.clippedMeshVolume << "," << b.detFMin << ","
              << b.detFMax << "," << b.maxStress << "," << b.wallGap;
        if (m_bodies > 1) {
            m_out << "," << b.bodyGap;
        }
        if (m_contact) {
            for (int a = 0; a < m_dim; ++a) {
                m_out << "," << b.contactForce[a];
            }
        }
    }
    if (m_bodies > 0) {
        m_out << "," << d.meshVolume << "," << d.clippedMeshVolume << "," << d.detFMin << ","
              << d.detFMax << "," << d.detFP01 << "," << d.detFP99 << "," << d.maxStress << ","
              << d.detBMinus1P01 << "," << d.detBMinus1P50 << "," << d.detBMinus1P99;
        if (m_stressRoughness) {
            m_out << "," << quality.interfaceRoughness << "," << quality.interiorRoughness;
        }
    }
    for (const double tau : wallShear) {
        m_out << "," << tau;
    }
    m_out << "," << wallSeconds << "\n";
    m_out.flush();
}

} // namespace cubefsi
