#include "io/Checkpoint.hpp"

#include "core/base/Error.hpp"
#include "core/base/Version.hpp"
#include "cube/CellLoops.hpp"
#include "io/CaseConfig.hpp"

#include "io/Hdf5.hpp"
#include "io/ParallelFile.hpp"
#include "io/ParticleRows.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

namespace cubefsi {

using namespace hdf5;

namespace {

std::string describeMesh(int dim, int n, const std::array<int, 3>& cubes,
                         const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
    std::ostringstream s;
    s << dim << "D, cubes " << cubes[0] << "x" << cubes[1];
    if (dim == 3) {
        s << "x" << cubes[2];
    }
    s << " of " << n << " cells, [" << lo[0] << ", " << hi[0] << "] x [" << lo[1] << ", " << hi[1]
      << "]";
    if (dim == 3) {
        s << " x [" << lo[2] << ", " << hi[2] << "]";
    }
    return s.str();
}

struct FileHeader {
    CheckpointHeader header;
    int dim = 0, cellsPerCube = 0, ghost = 0, bodies = 0;
    std::array<int, 3> cubes{0, 0, 0};
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    double dtPrev = 0.0, particleDtPrev = 0.0;
    int hasRhsHistory = 0;
    // solid_model.deformation of the run that wrote it (absent in files of
    // before the velocity-gradient model: those are reference_map).
    std::string deformation = enumName(kDeformationModelNames, DeformationModel::ReferenceMap);
};

// Reads the header of an open file; returns an error text ("" when fine).
std::string readHeader(hid_t file, const std::string& path, FileHeader& h) {
    if (!readAttribute(file, "format_version", &h.header.formatVersion, 1)) {
        return "'" + path + "' is not a cubefsi checkpoint (no format_version)";
    }
    if (h.header.formatVersion > kCheckpointFormatVersion) {
        return "'" + path + "' has checkpoint format " + std::to_string(h.header.formatVersion) +
               ", newer than this cubefsi reads (" + std::to_string(kCheckpointFormatVersion) + ")";
    }
    bool ok = readStringAttribute(file, "cubefsi_version", h.header.version) &&
              readStringAttribute(file, "case_name", h.header.caseName) &&
              readStringAttribute(file, "case_yaml", h.header.caseText) &&
              readAttribute(file, "step", &h.header.step, 1) &&
              readAttribute(file, "time", &h.header.time, 1) &&
              readAttribute(file, "ranks", &h.header.ranks, 1) &&
              readAttribute(file, "dimension", &h.dim, 1) &&
              readAttribute(file, "cells_per_cube", &h.cellsPerCube, 1) &&
              readAttribute(file, "ghost_width", &h.ghost, 1) &&
              readAttribute(file, "cubes", h.cubes.data(), 3) &&
              readAttribute(file, "lo", h.lo.data(), 3) &&
              readAttribute(file, "hi", h.hi.data(), 3) &&
              readAttribute(file, "num_bodies", &h.bodies, 1) &&
              readAttribute(file, "dt_prev", &h.dtPrev, 1) &&
              readAttribute(file, "particle_dt_prev", &h.particleDtPrev, 1) &&
              readAttribute(file, "has_rhs_history", &h.hasRhsHistory, 1);
    if (!ok) {
        return "'" + path + "' lacks a header attribute (a damaged or incomplete checkpoint)";
    }
    if (H5Aexists(file, "deformation_model") > 0 &&
        !readStringAttribute(file, "deformation_model", h.deformation)) {
        return "'" + path + "' has an unreadable deformation_model attribute";
    }
    return "";
}

std::string checkMatchesCase(const FileHeader& h, const CaseConfig& c, const std::string& path) {
    const int dim = c.domain.dimension;
    std::array<int, 3> cubes = c.mesh.cubes;
    std::array<double, 3> lo = c.domain.lo, hi = c.domain.hi;
    if (dim == 2) {
        cubes[2] = 1;
        lo[2] = h.lo[2];
        hi[2] = h.hi[2];
    }
    std::array<int, 3> fileCubes = h.cubes;
    if (h.dim == 2) {
        fileCubes[2] = 1;
    }
    const bool sameMesh = h.dim == dim && h.cellsPerCube == c.mesh.cellsPerCube &&
                          fileCubes == cubes && h.lo == lo && h.hi == hi && h.ghost == kGhostWidth;
    if (!sameMesh) {
        return "'" + path + "' is from another case: its mesh is " +
               describeMesh(h.dim, h.cellsPerCube, fileCubes, h.lo, h.hi) + ", the case's is " +
               describeMesh(dim, c.mesh.cellsPerCube, cubes, lo, hi);
    }
    if (h.bodies != static_cast<int>(c.solids.size())) {
        return "'" + path + "' is from another case: it holds " + std::to_string(h.bodies) +
               " solid bodies, the case has " + std::to_string(c.solids.size());
    }
    const std::string deformation = enumName(kDeformationModelNames, c.solidModel.deformation);
    if (h.bodies > 0 && h.deformation != deformation) {
        return "'" + path + "' was written by the " + h.deformation +
               " solid model; the case's solid_model.deformation is " + deformation +
               " (the particles' state differs; restart with the same model)";
    }
    return "";
}

RowBlocks myCubeRows(const SimulationState& s) {
    RowBlocks rows;
    forEachOwnedCube(s.grid(), s.partition(), [&](const OwnedCube& cube) {
        rows.first.push_back(static_cast<hsize_t>(cube.id));
        rows.count.push_back(1);
    });
    return rows;
}

void requireAscending(const SimulationState& s) {
    const std::vector<int>& mine = s.partition().myCubes();
    if (!std::is_sorted(mine.begin(), mine.end())) {
        throw InternalError(
            "checkpoint: the partition's local cubes are not in increasing id order");
    }
}

// The header: what the case was and where the run stood (attributes).
void writeHeader(hid_t root, const SimulationState& state, const CaseConfig& config,
                 const Comm& comm) {
    writeAttribute(root, "format_version", kCheckpointFormatVersion);
    writeStringAttribute(root, "cubefsi_version", cubefsiVersion());
    writeStringAttribute(root, "case_name", config.name);
    writeStringAttribute(root, "case_yaml", toYaml(config));
    writeAttribute(root, "step", state.step);
    writeAttribute(root, "time", state.time);
    writeAttribute(root, "dt_prev", state.dtPrev);
    writeAttribute(root, "particle_dt_prev", state.particleDtPrev);
    writeAttribute(root, "has_rhs_history", state.hasRhsHistory ? 1 : 0);
    writeStringAttribute(root, "deformation_model",
                         enumName(kDeformationModelNames, config.solidModel.deformation));
    writeAttribute(root, "ranks", comm.size());
    writeAttribute(root, "dimension", config.domain.dimension);
    writeAttribute(root, "cells_per_cube", config.mesh.cellsPerCube);
    writeAttribute(root, "ghost_width", kGhostWidth);
    std::array<int, 3> cubes = config.mesh.cubes;
    if (config.domain.dimension == 2) {
        cubes[2] = 1;
    }
    writeAttribute(root, "cubes", cubes.data(), 3);
    writeAttribute(root, "lo", config.domain.lo.data(), 3);
    writeAttribute(root, "hi", config.domain.hi.data(), 3);
    writeAttribute(root, "num_bodies", static_cast<int>(config.solids.size()));
}

IoError damaged(const std::string& path, const std::string& dataSet) {
    return IoError(
        "checkpoint '" + path + "': the data set " + dataSet +
        " is missing or damaged (absent, of the wrong shape, unreadable or failing its checksum)");
}

} // namespace

std::string checkpointDirectory(const CaseConfig& config) {
    return (std::filesystem::path(config.output.directory) / "checkpoints").string();
}

std::string checkpointPath(const CaseConfig& config, long long step) {
    char name[64];
    std::snprintf(name, sizeof name, "checkpoint_%09lld.h5", step);
    return (std::filesystem::path(checkpointDirectory(config)) / name).string();
}

void writeCheckpoint(const std::string& path, const SimulationState& state,
                     const CaseConfig& config, const Comm& comm) {
    requireAscending(state);
    const hsize_t numCubes = static_cast<hsize_t>(state.grid().numCubes());
    const ParticleContainer& particles = state.particles;
    const ParticleRows layout = particleRows(particles, state.grid().numCubes(), comm);
    // The velocity-gradient model's B and its rate are state; the reference
    // map's B is recomputed from X and is not written.
    const bool carriesB = config.solidModel.deformation == DeformationModel::VelocityGradient;
    const double particleWords = carriesB ? 27.0 : 15.0;
    double bytes =
        static_cast<double>(layout.total()) * particleWords * sizeof(double) + 8.0 * (numCubes + 1);
    for (const Field* field : state.cellFields()) {
        bytes += static_cast<double>(numCubes) * field->numComponents() *
                 field->layout().blockSize() * sizeof(double);
    }
    ParallelFile file(path, comm, "checkpoint", bytes, true);
    const hid_t root = file.get();
    try {
        writeHeader(root, state, config, comm);
    } catch (const IoError& e) {
        file.fail(e.what());
    }
    file.agree();
    {
        const RowBlocks cubeRows = myCubeRows(state);
        H5Id fields(H5Gcreate2(root, "fields", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        for (const Field* field : state.cellFields()) {
            const hsize_t width =
                static_cast<hsize_t>(field->numComponents()) * field->layout().blockSize();
            writeRows(file, fields.get(), field->name().c_str(), numCubes, width, cubeRows,
                      field->data());
        }
    }
    {
        // Particles: every member in (cube, id) order.
        const std::vector<long long>& offsets = layout.offsets;
        const hsize_t total = static_cast<hsize_t>(layout.total());
        const RowBlocks& particleRows = layout.rows;
        std::vector<long long> ids;
        std::vector<int> bodies;
        std::vector<double> x, X, volume, vPrev, wrap, B, BRate;
        for (int l = 0; l < particles.numSets(); ++l) {
            const ParticleSet& set = particles.set(l);
            for (std::size_t p = 0; p < set.size(); ++p) {
                for (int c = 0; carriesB && c < ParticleSet::kCauchyGreenComponents; ++c) {
                    B.push_back(set.leftCauchyGreen(c)[p]);
                    BRate.push_back(set.cauchyGreenRatePrev(c)[p]);
                }
                ids.push_back(static_cast<long long>(set.ids()[p]));
                bodies.push_back(set.bodies()[p]);
                volume.push_back(set.volume()[p]);
                for (int a = 0; a < 3; ++a) {
                    x.push_back(set.x(a)[p]);
                    X.push_back(set.refMap(a)[p]);
                    vPrev.push_back(set.vPrev(a)[p]);
                    wrap.push_back(set.wrapShift(a)[p]);
                }
            }
        }
        H5Id group(H5Gcreate2(root, "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
        RowBlocks offsetRows;
        if (comm.isRoot()) {
            offsetRows.first.push_back(0);
            offsetRows.count.push_back(offsets.size());
        }
        std::vector<long long> rootOffsets = comm.isRoot() ? offsets : std::vector<long long>{};
        writeRows(file, group.get(), "cube_offsets", offsets.size(), 1, offsetRows, rootOffsets);
        writeRows(file, group.get(), "id", total, 1, particleRows, ids);
        writeRows(file, group.get(), "body", total, 1, particleRows, bodies);
        writeRows(file, group.get(), "x", total, 3, particleRows, x);
        writeRows(file, group.get(), "reference_map", total, 3, particleRows, X);
        writeRows(file, group.get(), "volume", total, 1, particleRows, volume);
        writeRows(file, group.get(), "v_prev", total, 3, particleRows, vPrev);
        writeRows(file, group.get(), "wrap_shift", total, 3, particleRows, wrap);
        if (carriesB) {
            writeRows(file, group.get(), "left_cauchy_green", total, 6, particleRows, B);
            writeRows(file, group.get(), "cauchy_green_rate_prev", total, 6, particleRows, BRate);
        }
    }
    // Test hook: widen the window in which a kill leaves a partial .tmp.
    if (const char* delay = std::getenv("CUBEFSI_TEST_CHECKPOINT_DELAY")) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(delay)));
    }
    file.commit();
}

CheckpointHeader readCheckpointHeader(const std::string& path, const Comm& comm) {
    silenceHdf5();
    std::string problem;
    FileHeader h;
    if (comm.isRoot()) {
        if (!std::filesystem::is_regular_file(path)) {
            problem = "checkpoint '" + path + "' does not exist";
        } else {
            H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
            problem = file.valid()
                          ? readHeader(file.get(), path, h)
                          : "cannot open checkpoint '" + path + "' (truncated or not an HDF5 file)";
        }
    }
    comm.broadcast(problem);
    if (!problem.empty()) {
        throw IoError(problem);
    }
    comm.broadcast(h.header.version);
    comm.broadcast(h.header.caseName);
    comm.broadcast(h.header.caseText);
    MPI_Bcast(&h.header.step, 1, MPI_LONG_LONG, 0, comm.raw());
    MPI_Bcast(&h.header.time, 1, MPI_DOUBLE, 0, comm.raw());
    MPI_Bcast(&h.header.ranks, 1, MPI_INT, 0, comm.raw());
    MPI_Bcast(&h.header.formatVersion, 1, MPI_INT, 0, comm.raw());
    return h.header;
}

CheckpointHeader readCheckpoint(const std::string& path, SimulationState& state,
                                const CaseConfig& config, const Comm& comm) {
    silenceHdf5();
    requireAscending(state);
    readCheckpointHeader(path, comm); // existence, openable, format (same verdict everywhere)
    H5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    H5Pset_fapl_mpio(fapl.get(), comm.raw(), MPI_INFO_NULL);
    H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()), H5Fclose);
    if (!file.valid()) {
        throw IoError("cannot open checkpoint '" + path + "' (truncated or not an HDF5 file)");
    }
    FileHeader h;
    std::string problem = readHeader(file.get(), path, h);
    if (problem.empty()) {
        problem = checkMatchesCase(h, config, path);
    }
    if (!problem.empty()) {
        throw IoError(problem); // every rank read the same attributes
    }
    // Data: independent reads, then one verdict for all ranks.
    std::string missing;
    auto verdict = [&](bool ok, const std::string& what) {
        if (comm.anyTrue(!ok) && missing.empty()) {
            missing = what;
        }
    };
    const hsize_t numCubes = static_cast<hsize_t>(state.grid().numCubes());
    const RowBlocks cubeRows = myCubeRows(state);
    const bool hasFields = H5Lexists(file.get(), "fields", H5P_DEFAULT) > 0;
    verdict(hasFields, "/fields");
    if (hasFields) {
        H5Id fields(H5Gopen2(file.get(), "fields", H5P_DEFAULT), H5Gclose);
        for (Field* field : state.cellFields()) {
            const std::string& name = field->name();
            const hsize_t width =
                static_cast<hsize_t>(field->numComponents()) * field->layout().blockSize();
            std::vector<double> values;
            const bool ok = readRows(fields.get(), name.c_str(), numCubes, width, cubeRows, values);
            verdict(ok, "/fields/" + name);
            if (ok && missing.empty()) {
                field->data() = std::move(values);
            }
        }
    }
    const bool hasParticles = H5Lexists(file.get(), "particles", H5P_DEFAULT) > 0;
    verdict(hasParticles, "/particles");
    if (!missing.empty()) {
        throw damaged(path, missing);
    }
    H5Id group(H5Gopen2(file.get(), "particles", H5P_DEFAULT), H5Gclose);
    std::vector<long long> offsets;
    RowBlocks all;
    all.first.push_back(0);
    all.count.push_back(numCubes + 1);
    verdict(readRows(group.get(), "cube_offsets", numCubes + 1, 1, all, offsets),
            "/particles/cube_offsets");
    if (!missing.empty()) {
        throw damaged(path, missing);
    }
    const hsize_t total = static_cast<hsize_t>(offsets.back());
    RowBlocks particleRows;
    ParticleContainer& particles = state.particles;
    for (int l = 0; l < particles.numSets(); ++l) {
        const auto c = static_cast<std::size_t>(particles.cube(l));
        particleRows.first.push_back(static_cast<hsize_t>(offsets[c]));
        particleRows.count.push_back(static_cast<hsize_t>(offsets[c + 1] - offsets[c]));
    }
    std::vector<long long> ids;
    std::vector<int> bodies;
    std::vector<double> x, X, volume, vPrev, wrap;
    verdict(readRows(group.get(), "id", total, 1, particleRows, ids), "/particles/id");
    verdict(readRows(group.get(), "body", total, 1, particleRows, bodies), "/particles/body");
    verdict(readRows(group.get(), "x", total, 3, particleRows, x), "/particles/x");
    verdict(readRows(group.get(), "reference_map", total, 3, particleRows, X),
            "/particles/reference_map");
    verdict(readRows(group.get(), "volume", total, 1, particleRows, volume), "/particles/volume");
    verdict(readRows(group.get(), "v_prev", total, 3, particleRows, vPrev), "/particles/v_prev");
    verdict(readRows(group.get(), "wrap_shift", total, 3, particleRows, wrap),
            "/particles/wrap_shift");
    const bool carriesB = config.solidModel.deformation == DeformationModel::VelocityGradient;
    std::vector<double> B, BRate;
    if (carriesB) {
        verdict(readRows(group.get(), "left_cauchy_green", total, 6, particleRows, B),
                "/particles/left_cauchy_green");
        verdict(readRows(group.get(), "cauchy_green_rate_prev", total, 6, particleRows, BRate),
                "/particles/cauchy_green_rate_prev");
    }
    if (!missing.empty()) {
        throw damaged(path, missing);
    }
    std::size_t at = 0;
    for (int l = 0; l < particles.numSets(); ++l) {
        ParticleSet& set = particles.set(l);
        set.clear();
        for (hsize_t n = 0; n < particleRows.count[static_cast<std::size_t>(l)]; ++n, ++at) {
            Particle p;
            p.id = static_cast<GlobalId>(ids[at]);
            p.body = bodies[at];
            p.volume = volume[at];
            p.x = Vec3(x[3 * at], x[3 * at + 1], x[3 * at + 2]);
            p.X = Vec3(X[3 * at], X[3 * at + 1], X[3 * at + 2]);
            p.vPrev = Vec3(vPrev[3 * at], vPrev[3 * at + 1], vPrev[3 * at + 2]);
            p.wrapShift = Vec3(wrap[3 * at], wrap[3 * at + 1], wrap[3 * at + 2]);
            for (std::size_t c = 0; carriesB && c < 6; ++c) {
                p.leftCauchyGreen[c] = B[6 * at + c];
                p.cauchyGreenRatePrev[c] = BRate[6 * at + c];
            }
            set.push(p);
        }
    }
    state.step = h.header.step;
    state.time = h.header.time;
    state.dtPrev = h.dtPrev;
    state.particleDtPrev = h.particleDtPrev;
    state.hasRhsHistory = h.hasRhsHistory != 0;
    return h.header;
}

std::string latestCheckpoint(const CaseConfig& config, const Comm& comm) {
    std::vector<std::string> candidates;
    if (comm.isRoot()) {
        const std::regex pattern("checkpoint_([0-9]+)\\.h5");
        std::error_code ec;
        for (const auto& entry :
             std::filesystem::directory_iterator(checkpointDirectory(config), ec)) {
            if (std::regex_match(entry.path().filename().string(), pattern)) {
                candidates.push_back(entry.path().string());
            }
        }
        std::sort(candidates.rbegin(), candidates.rend()); // fixed-width step: newest first
    }
    std::string list;
    for (const std::string& c : candidates) {
        list += c + "\n";
    }
    comm.broadcast(list);
    std::istringstream in(list);
    for (std::string c; std::getline(in, c);) {
        try {
            readCheckpointHeader(c, comm);
            return c;
        } catch (const IoError&) {
            // an unreadable file: try the next older one
        }
    }
    throw IoError("--restart latest: no readable checkpoint in '" + checkpointDirectory(config) +
                  "'");
}

void pruneCheckpoints(const CaseConfig& config, int keep, const Comm& comm) {
    if (comm.isRoot()) {
        const std::regex pattern("checkpoint_([0-9]+)\\.h5");
        std::vector<std::filesystem::path> files;
        std::error_code ec;
        for (const auto& entry :
             std::filesystem::directory_iterator(checkpointDirectory(config), ec)) {
            if (std::regex_match(entry.path().filename().string(), pattern)) {
                files.push_back(entry.path());
            }
        }
        std::sort(files.begin(), files.end());
        for (std::size_t n = 0; n + static_cast<std::size_t>(keep) < files.size(); ++n) {
            std::filesystem::remove(files[n], ec);
        }
    }
    comm.barrier();
}

} // namespace cubefsi
