#include "io/SnapshotWriter.hpp"

#include "core/base/Error.hpp"
#include "core/solid/DeformationGradient.hpp"
#include "io/Hdf5.hpp"
#include "io/ParallelFile.hpp"
#include "io/ParticleRows.hpp"
#include "io/TextFile.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <optional>
#include <sstream>

namespace cubefsi {

using namespace hdf5;

namespace {

std::string snapshotName(long long step) {
    char name[64];
    std::snprintf(name, sizeof name, "snapshot_%09lld.h5", step);
    return std::string("snapshots/") + name;
}

bool wants(const CaseConfig& c, const char* field) {
    return std::find(c.output.fields.begin(), c.output.fields.end(), field) !=
           c.output.fields.end();
}

// Cell fields a snapshot can hold: name, components (1 scalar, 3 vector,
// 9 tensor) and whether the case can provide it.
struct CellOutput {
    const char* name;
    int components;
};

std::vector<CellOutput> cellOutputs(const CaseConfig& c) {
    std::vector<CellOutput> out;
    const bool solid = !c.solids.empty();
    for (const CellOutput& o :
         {CellOutput{"velocity", 3}, CellOutput{"pressure", 1}, CellOutput{"density", 1},
          CellOutput{"viscosity", 1}, CellOutput{"volume_fraction", 1}, CellOutput{"divergence", 1},
          CellOutput{"reference_map", 3}, CellOutput{"deformation", 9}}) {
        const std::string n = o.name;
        if (wants(c, o.name) && (solid || (n != "reference_map" && n != "deformation"))) {
            out.push_back(o);
        }
    }
    return out;
}

// A global cell array [z][y][x][component] written block by block: each
// cube's n^d cells (independent writes; the data set is created by all).
void writeCells(ParallelFile& file, hid_t group, const char* name, const SimulationState& s,
                int comps,
                const std::function<double(int cube, int i, int j, int k, int c)>& value) {
    const CubeGrid& g = s.grid();
    const int d = g.dimension();
    const int n = g.cellsPerCube();
    const Int3 cells = g.globalCells();
    std::vector<hsize_t> dims;
    if (d == 3) {
        dims.push_back(static_cast<hsize_t>(cells[2]));
    }
    dims.push_back(static_cast<hsize_t>(cells[1]));
    dims.push_back(static_cast<hsize_t>(cells[0]));
    if (comps > 1) {
        dims.push_back(static_cast<hsize_t>(comps));
    }
    H5Id space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
    H5Id set(H5Dcreate2(group, name, H5T_NATIVE_DOUBLE, space.get(), H5P_DEFAULT, H5P_DEFAULT,
                        H5P_DEFAULT),
             H5Dclose);
    if (!set.valid()) {
        file.fail(std::string("cannot create the data set ") + name);
    }
    file.agree();
    const int nz = d == 3 ? n : 1;
    std::vector<double> block(static_cast<std::size_t>(n) * n * nz * comps);
    for (int cube = 0; cube < s.partition().numMyCubes(); ++cube) {
        const Int3 origin = g.cellOrigin(s.partition().myCubes()[static_cast<std::size_t>(cube)]);
        std::size_t at = 0;
        for (int k = 0; k < nz; ++k) {
            for (int j = 0; j < n; ++j) {
                for (int i = 0; i < n; ++i) {
                    for (int c = 0; c < comps; ++c) {
                        block[at++] = value(cube, i, j, k, c);
                    }
                }
            }
        }
        std::vector<hsize_t> start, count;
        if (d == 3) {
            start.push_back(static_cast<hsize_t>(origin[2]));
            count.push_back(static_cast<hsize_t>(n));
        }
        start.push_back(static_cast<hsize_t>(origin[1]));
        start.push_back(static_cast<hsize_t>(origin[0]));
        count.push_back(static_cast<hsize_t>(n));
        count.push_back(static_cast<hsize_t>(n));
        if (comps > 1) {
            start.push_back(0);
            count.push_back(static_cast<hsize_t>(comps));
        }
        H5Id fileSpace(H5Dget_space(set.get()), H5Sclose);
        H5Sselect_hyperslab(fileSpace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(),
                            nullptr);
        const hsize_t size = block.size();
        H5Id memSpace(H5Screate_simple(1, &size, nullptr), H5Sclose);
        if (H5Dwrite(set.get(), H5T_NATIVE_DOUBLE, memSpace.get(), fileSpace.get(), H5P_DEFAULT,
                     block.data()) < 0) {
            file.fail(std::string("cannot write the data set ") + name);
            break;
        }
    }
    file.agree(); // independent writes: the ranks agree once all are done
}

std::string attributeType(int comps) {
    return comps == 1 ? "Scalar" : comps == 3 ? "Vector" : "Tensor";
}

} // namespace

SnapshotWriter::SnapshotWriter(const CaseConfig& config, const Comm& comm, long long resumeStep)
    : m_config(config), m_comm(comm), m_everySteps(config.output.everySteps),
      m_everyTime(config.output.everyTime, 0.0) {
    const std::filesystem::path index =
        std::filesystem::path(config.output.directory) / "snapshots.csv";
    std::string kept;
    if (comm.isRoot() && resumeStep >= 0) {
        std::ifstream in(index);
        std::string line;
        std::getline(in, line); // header
        while (std::getline(in, line)) {
            long long step = 0, count = 0;
            double time = 0.0;
            if (std::sscanf(line.c_str(), "%lld,%lf,%lld", &step, &time, &count) == 3 &&
                step <= resumeStep) {
                kept += line + "\n";
            }
        }
    }
    comm.broadcast(kept);
    std::istringstream rows(kept);
    for (std::string line; std::getline(rows, line);) {
        Entry e{0, 0.0, 0};
        std::sscanf(line.c_str(), "%lld,%lf,%lld", &e.step, &e.time, &e.particles);
        m_series.push_back(e);
    }
    if (!m_series.empty()) {
        m_everyTime = TimeSchedule(config.output.everyTime, m_series.back().time);
    }
}

std::string SnapshotWriter::fieldsXdmfPath() const {
    return (std::filesystem::path(m_config.output.directory) / "fields.xmf").string();
}

std::string SnapshotWriter::particlesXdmfPath() const {
    return (std::filesystem::path(m_config.output.directory) / "particles.xmf").string();
}

bool SnapshotWriter::due(const SimulationState& state, bool force) {
    if (!enabled() || (!m_series.empty() && m_series.back().step == state.step)) {
        return false; // off, or already written (e.g. the restart step)
    }
    const bool timeDue = m_everyTime.due(state.time);
    return timeDue || force || (m_everySteps > 0 && state.step % m_everySteps == 0);
}

void SnapshotWriter::write(const Simulation& simulation) {
    silenceHdf5();
    const SimulationState& s = simulation.state();
    const CubeLayout& L = s.layout();
    const int d = s.dimension();
    const std::filesystem::path dir(m_config.output.directory);
    const std::string relative = snapshotName(s.step);
    const std::string path = (dir / relative).string();
    // Collective; its total is the particle count of the file and the index.
    std::optional<ParticleRows> layout;
    if (wants(m_config, "particles")) {
        layout = particleRows(s.particles, s.grid().numCubes(), m_comm);
    }
    const long long particleCount = layout ? layout->total() : 0;
    {
        double bytes = 20.0 * sizeof(double) * static_cast<double>(particleCount);
        for (const CellOutput& o : cellOutputs(m_config)) {
            bytes += static_cast<double>(s.grid().numCubes()) *
                     std::pow(s.grid().cellsPerCube(), d) * o.components * sizeof(double);
        }
        ParallelFile file(path, m_comm, "snapshot", bytes, false);
        try {
            writeAttribute(file.get(), "step", s.step);
            writeAttribute(file.get(), "time", s.time);
        } catch (const IoError& e) {
            file.fail(e.what());
        }
        file.agree();
        H5Id cells(H5Gcreate2(file.get(), "cells", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                   H5Gclose);
        const Solid* solid = simulation.solid();
        Field referenceMap("reference_map", L, s.partition().numMyCubes(), d);
        if (solid != nullptr && wants(m_config, "reference_map")) {
            solid->referenceMapAtCells(referenceMap);
        }
        const Real invH = 1.0 / s.grid().dx();
        for (const CellOutput& o : cellOutputs(m_config)) {
            const std::string name = o.name;
            std::function<double(int, int, int, int, int)> value;
            if (name == "velocity") {
                value = [&](int cube, int i, int j, int k, int c) {
                    return c < d ? s.velocity.view(cube, c)(i, j, k) : 0.0;
                };
            } else if (name == "pressure" || name == "density" || name == "viscosity" ||
                       name == "volume_fraction") {
                const Field& f = name == "pressure"    ? s.pressure
                                 : name == "density"   ? s.density
                                 : name == "viscosity" ? s.viscosity
                                                       : s.volumeFraction;
                value = [&f](int cube, int i, int j, int k, int) { return f.view(cube)(i, j, k); };
            } else if (name == "divergence") {
                value = [&](int cube, int i, int j, int k, int) {
                    double div = 0.0;
                    for (int a = 0; a < d; ++a) {
                        const ConstFieldView uf = s.faceVelocity.view(cube, a);
                        div += uf(i + (a == 0), j + (a == 1), k + (a == 2)) - uf(i, j, k);
                    }
                    return div * invH;
                };
            } else if (name == "reference_map") {
                value = [&](int cube, int i, int j, int k, int c) {
                    return c < d ? referenceMap.cview(cube, c)(i, j, k) : 0.0;
                };
            } else { // deformation: F at cells, 3x3 row-major (identity rows/cols padded in 2D)
                value = [&](int cube, int i, int j, int k, int c) {
                    const int r = c / 3, col = c % 3;
                    if (r >= d || col >= d) {
                        return r == col ? 1.0 : 0.0;
                    }
                    const DeformationGradient* F = solid->cellDeformation();
                    return F != nullptr ? F->values().view(cube, r * d + col)(i, j, k) : 0.0;
                };
            }
            writeCells(file, cells.get(), o.name, s, o.components, value);
        }
        cells.close();
        if (layout) {
            const ParticleContainer& particles = s.particles;
            const RowBlocks& rows = layout->rows;
            std::vector<long long> ids;
            std::vector<int> bodies;
            std::vector<int> vertex; // the Polyvertex connectivity: a particle's global row
            std::vector<double> x, X, detF, sigma;
            for (int l = 0; l < particles.numSets(); ++l) {
                const ParticleSet& set = particles.set(l);
                const auto first = static_cast<long long>(rows.first[static_cast<std::size_t>(l)]);
                for (std::size_t p = 0; p < set.size(); ++p) {
                    vertex.push_back(static_cast<int>(first + static_cast<long long>(p)));
                    ids.push_back(static_cast<long long>(set.ids()[p]));
                    bodies.push_back(set.bodies()[p]);
                    Eigen::Matrix3d F;
                    for (int a = 0; a < 3; ++a) {
                        x.push_back(set.x(a)[p]);
                        X.push_back(set.refMap(a)[p]);
                        for (int b = 0; b < 3; ++b) {
                            F(a, b) = set.defGrad(ParticleSet::defGradIndex(a, b))[p];
                        }
                    }
                    detF.push_back(F.determinant());
                    // The full 3 x 3 tensor, row-major: ParaView's XDMF readers
                    // disagree on the order of a 6-component symmetric tensor.
                    for (int a = 0; a < 3; ++a) {
                        for (int b = 0; b < 3; ++b) {
                            sigma.push_back(set.sigma(stressIndex(a, b))[p]);
                        }
                    }
                }
            }
            const hsize_t total = static_cast<hsize_t>(particleCount);
            H5Id group(H5Gcreate2(file.get(), "particles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                       H5Gclose);
            writeRows(file, group.get(), "x", total, 3, rows, x);
            writeRows(file, group.get(), "reference_map", total, 3, rows, X);
            writeRows(file, group.get(), "id", total, 1, rows, ids);
            writeRows(file, group.get(), "body", total, 1, rows, bodies);
            writeRows(file, group.get(), "det_F", total, 1, rows, detF);
            writeRows(file, group.get(), "sigma", total, 9, rows, sigma);
            writeRows(file, group.get(), "vertex", total, 1, rows, vertex);
        }
        file.commit();
    }
    m_series.push_back(Entry{s.step, s.time, particleCount});
    std::string problem;
    if (m_comm.isRoot()) {
        std::ostringstream index;
        index << "step,time,particles\n" << std::setprecision(17);
        for (const Entry& e : m_series) {
            index << e.step << "," << e.time << "," << e.particles << "\n";
        }
        problem = replaceTextFile((dir / "snapshots.csv").string(), index.str());
        if (problem.empty()) {
            problem = writeXdmf();
        }
    }
    m_comm.broadcast(problem);
    if (!problem.empty()) {
        throw IoError("snapshot: " + problem);
    }
}

std::string SnapshotWriter::writeXdmf() const {
    const int d = m_config.domain.dimension;
    const Int3 cubes{m_config.mesh.cubes[0], m_config.mesh.cubes[1],
                     d == 3 ? m_config.mesh.cubes[2] : 1};
    const int n = m_config.mesh.cellsPerCube;
    const double h = m_config.dx();
    const auto& lo = m_config.domain.lo;
    // Always a 3D mesh, extents slowest axis (z) first. A 2D case is one layer
    // of cells of thickness h below the particles' plane z = 0: ParaView's
    // readers put a 2DCoRectMesh in the y-z plane, and the legacy reader
    // cannot read cell data on a mesh one node thick.
    const Int3 cells{cubes[0] * n, cubes[1] * n, d == 3 ? cubes[2] * n : 1};
    const double zOrigin = d == 3 ? lo[2] : -h;
    std::ostringstream cellDims, nodeDims, origin, spacing;
    origin << std::setprecision(17);
    spacing << std::setprecision(17);
    cellDims << cells[2] << " " << cells[1] << " " << cells[0];
    nodeDims << cells[2] + 1 << " " << cells[1] + 1 << " " << cells[0] + 1;
    origin << zOrigin << " " << lo[1] << " " << lo[0];
    spacing << h << " " << h << " " << h;
    const std::string mesh = "3DCoRectMesh";
    const std::string geometry = "ORIGIN_DXDYDZ";
    auto header = [](std::ostream& o, const char* name) {
        o << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf "
             "Version=\"2.0\">\n <Domain>\n"
          << "  <Grid Name=\"" << name
          << "\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    };
    auto footer = [](std::ostream& o) { o << "  </Grid>\n </Domain>\n</Xdmf>\n"; };
    const std::vector<CellOutput> outputs = cellOutputs(m_config);
    std::string problem;
    if (!outputs.empty()) {
        std::ostringstream x;
        header(x, "fields");
        for (const Entry& e : m_series) {
            const std::string file = snapshotName(e.step);
            x << "   <Grid Name=\"mesh\" GridType=\"Uniform\">\n    <Time Value=\""
              << std::setprecision(17) << e.time << "\"/>\n    <Topology TopologyType=\"" << mesh
              << "\" Dimensions=\"" << nodeDims.str() << "\"/>\n"
              << "    <Geometry GeometryType=\"" << geometry << "\">\n"
              << "     <DataItem Format=\"XML\" Dimensions=\"3\">" << origin.str()
              << "</DataItem>\n"
              << "     <DataItem Format=\"XML\" Dimensions=\"3\">" << spacing.str()
              << "</DataItem>\n"
              << "    </Geometry>\n";
            for (const CellOutput& o : outputs) {
                x << "    <Attribute Name=\"" << o.name << "\" AttributeType=\""
                  << attributeType(o.components)
                  << "\" Center=\"Cell\">\n     <DataItem Format=\"HDF\" NumberType=\"Float\" "
                     "Precision=\"8\" "
                  << "Dimensions=\"" << cellDims.str()
                  << (o.components > 1 ? " " + std::to_string(o.components) : "") << "\">" << file
                  << ":/cells/" << o.name << "</DataItem>\n    </Attribute>\n";
            }
            x << "   </Grid>\n";
        }
        footer(x);
        problem = replaceTextFile(fieldsXdmfPath(), x.str());
    }
    if (wants(m_config, "particles") && problem.empty()) {
        std::ostringstream x;
        header(x, "particles");
        for (const Entry& e : m_series) {
            const std::string file = snapshotName(e.step);
            const std::string count = std::to_string(e.particles);
            // Precision 4 for the int data sets (body, vertex), 8 for the rest.
            auto item = [&](const char* name, int comps, const char* type, int precision) {
                std::ostringstream o;
                o << "<DataItem Format=\"HDF\" NumberType=\"" << type << "\" Precision=\""
                  << precision << "\" Dimensions=\"" << count
                  << (comps > 1 ? " " + std::to_string(comps) : "") << "\">" << file
                  << ":/particles/" << name << "</DataItem>";
                return o.str();
            };
            x << "   <Grid Name=\"particles\" GridType=\"Uniform\">\n    <Time Value=\""
              << std::setprecision(17) << e.time
              << "\"/>\n    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << count
              << "\" NodesPerElement=\"1\">\n     " << item("vertex", 1, "Int", 4)
              << "\n    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n     "
              << item("x", 3, "Float", 8) << "\n    </Geometry>\n";
            const struct {
                const char* name;
                int comps;
                const char* type;
                int precision;
            } attributes[] = {{"reference_map", 3, "Float", 8},
                              {"det_F", 1, "Float", 8},
                              {"sigma", 9, "Float", 8},
                              {"body", 1, "Int", 4},
                              {"id", 1, "Int", 8}};
            for (const auto& a : attributes) {
                x << "    <Attribute Name=\"" << a.name << "\" AttributeType=\""
                  << attributeType(a.comps) << "\" Center=\"Node\">\n     "
                  << item(a.name, a.comps, a.type, a.precision) << "\n    </Attribute>\n";
            }
            x << "   </Grid>\n";
        }
        footer(x);
        problem = replaceTextFile(particlesXdmfPath(), x.str());
    }
    return problem;
}

std::string SnapshotWriter::writeFailure(const Simulation& simulation, const std::string& message) {
    write(simulation);
    const std::filesystem::path dir(m_config.output.directory);
    const std::string path = (dir / snapshotName(simulation.state().step)).string();
    // Rank 0 adds the attribute; every rank learns whether it could.
    int ok = 1;
    if (m_comm.isRoot()) {
        H5Id file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
        ok = file.valid() && H5Aexists(file.get(), "failure") == 0 ? 1 : 0;
        if (ok) {
            try {
                writeStringAttribute(file.get(), "failure", message);
            } catch (const IoError&) {
                ok = 0;
            }
        }
    }
    MPI_Bcast(&ok, 1, MPI_INT, 0, m_comm.raw());
    if (!ok) {
        throw IoError("snapshot: cannot add the failure message to '" + path + "'");
    }
    return path;
}

} // namespace cubefsi
