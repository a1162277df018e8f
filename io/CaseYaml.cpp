// The case written back as YAML (toYaml) and compared key by key
// (differingKeys): the inverse of the reader in CaseConfig.cpp, with the
// same name tables.
#include "io/CaseConfig.hpp"

#include "io/CaseReader.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace cubefsi {

// ---- emitting ---------------------------------------------------------------

namespace {

void emitNumber(YAML::Emitter& e, double v) {
    // Shortest exact text: reads back to the same double, and stays readable.
    e << formatNumber(v);
}

template <class T> void emitVector(YAML::Emitter& e, const std::array<T, 3>& v, int dim) {
    e << YAML::Flow << YAML::BeginSeq;
    for (int a = 0; a < dim; ++a) {
        if constexpr (std::is_same_v<T, double>) {
            emitNumber(e, v[a]);
        } else {
            e << v[a];
        }
    }
    e << YAML::EndSeq;
}

void emitShape(YAML::Emitter& e, const ShapeConfig& s, int dim) {
    e << YAML::BeginMap;
    e << YAML::Key << "type" << YAML::Value << enumName(kShapeKindNames, s.kind);
    switch (s.kind) {
    case ShapeKind::Circle:
    case ShapeKind::Sphere:
        e << YAML::Key << "center" << YAML::Value;
        emitVector(e, s.center, dim);
        e << YAML::Key << "radius" << YAML::Value;
        emitNumber(e, s.radius);
        break;
    case ShapeKind::Rectangle:
    case ShapeKind::Box:
        e << YAML::Key << "lo" << YAML::Value;
        emitVector(e, s.lo, dim);
        e << YAML::Key << "hi" << YAML::Value;
        emitVector(e, s.hi, dim);
        break;
    case ShapeKind::Slab:
        e << YAML::Key << "axis" << YAML::Value << axisName(std::clamp(s.axis, 0, 2));
        e << YAML::Key << "from" << YAML::Value;
        emitNumber(e, s.from);
        e << YAML::Key << "to" << YAML::Value;
        emitNumber(e, s.to);
        break;
    case ShapeKind::Union:
    case ShapeKind::Difference:
        e << YAML::Key << "of" << YAML::Value << YAML::BeginSeq;
        for (const ShapeConfig& p : s.parts) {
            emitShape(e, p, dim);
        }
        e << YAML::EndSeq;
        break;
    }
    e << YAML::EndMap;
}

} // namespace

std::string toYaml(const CaseConfig& c) {
    const int dim = c.domain.dimension;
    YAML::Emitter e;
    e << YAML::BeginMap;
    e << YAML::Key << "name" << YAML::Value << c.name;

    e << YAML::Key << "domain" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "dimension" << YAML::Value << dim;
    e << YAML::Key << "lo" << YAML::Value;
    emitVector(e, c.domain.lo, dim);
    e << YAML::Key << "hi" << YAML::Value;
    emitVector(e, c.domain.hi, dim);
    e << YAML::EndMap;

    e << YAML::Key << "mesh" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "cubes" << YAML::Value;
    emitVector(e, c.mesh.cubes, dim);
    e << YAML::Key << "cells_per_cube" << YAML::Value << c.mesh.cellsPerCube;
    e << YAML::EndMap;

    e << YAML::Key << "fluid" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "density" << YAML::Value;
    emitNumber(e, c.fluid.density);
    e << YAML::Key << "viscosity" << YAML::Value;
    emitNumber(e, c.fluid.viscosity);
    e << YAML::Key << "gravity" << YAML::Value;
    emitVector(e, c.fluid.gravity, dim);
    e << YAML::Key << "viscous_time_integration" << YAML::Value
      << enumName(kViscousIntegrationNames, c.fluid.viscousIntegration);
    e << YAML::Key << "viscous_tolerance" << YAML::Value;
    emitNumber(e, c.fluid.viscousTolerance);
    e << YAML::EndMap;

    e << YAML::Key << "boundary" << YAML::Value << YAML::BeginMap;
    for (int f = 0; f < 2 * dim; ++f) {
        const FaceConfig& face = c.boundary.faces[f];
        e << YAML::Key << faceName(f) << YAML::Value << YAML::Flow << YAML::BeginMap;
        e << YAML::Key << "type" << YAML::Value << faceTypeName(face.type);
        if (face.type == FaceType::Wall || face.type == FaceType::Inflow) {
            e << YAML::Key << "velocity" << YAML::Value;
            emitVector(e, face.velocity, dim);
            if (face.exactProfile) {
                e << YAML::Key << "profile" << YAML::Value << "exact";
            }
            if (face.oscillation > 0.0) {
                e << YAML::Key << "oscillation" << YAML::Value;
                emitNumber(e, face.oscillation);
            }
        }
        e << YAML::EndMap;
    }
    e << YAML::EndMap;

    e << YAML::Key << "solids" << YAML::Value;
    if (c.solids.empty()) {
        e << YAML::Flow;
    }
    e << YAML::BeginSeq;
    for (const SolidConfig& s : c.solids) {
        e << YAML::BeginMap;
        e << YAML::Key << "name" << YAML::Value << s.name;
        e << YAML::Key << "shape" << YAML::Value;
        emitShape(e, s.shape, dim);
        e << YAML::Key << "material" << YAML::Value << YAML::BeginMap;
        e << YAML::Key << "density" << YAML::Value;
        emitNumber(e, s.material.density);
        e << YAML::Key << "shear_modulus" << YAML::Value;
        emitNumber(e, s.material.shearModulus);
        e << YAML::Key << "viscosity" << YAML::Value;
        emitNumber(e, s.material.viscosity);
        e << YAML::EndMap;
        e << YAML::Key << "particles_per_cell" << YAML::Value;
        emitVector(e, s.particlesPerCell, dim);
        e << YAML::Key << "velocity" << YAML::Value;
        emitVector(e, s.velocity, dim);
        e << YAML::EndMap;
    }
    e << YAML::EndSeq;

    e << YAML::Key << "time" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "end" << YAML::Value;
    emitNumber(e, c.time.end);
    if (c.time.mode == TimeStepMode::Fixed) {
        e << YAML::Key << "dt" << YAML::Value;
        emitNumber(e, c.time.dt);
    } else {
        e << YAML::Key << "cfl" << YAML::Value;
        emitNumber(e, c.time.cfl);
        e << YAML::Key << "max_dt" << YAML::Value;
        emitNumber(e, c.time.maxDt);
    }
    e << YAML::Key << "max_steps" << YAML::Value << c.time.maxSteps;
    e << YAML::Key << "walltime_limit" << YAML::Value;
    emitNumber(e, c.time.walltimeLimit);
    e << YAML::EndMap;

    e << YAML::Key << "solid_model" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "particle_velocity" << YAML::Value
      << enumName(kParticleVelocityNames, c.solidModel.particleVelocity);
    e << YAML::Key << "artificial_viscosity" << YAML::Value;
    emitNumber(e, c.solidModel.artificialViscosity);
    e << YAML::Key << "volume_fraction_kernel" << YAML::Value
      << enumName(kVolumeFractionKernelNames, c.solidModel.volumeFractionKernel);
    e << YAML::Key << "stress_transfer" << YAML::Value
      << enumName(kStressTransferNames, c.solidModel.stressTransfer);
    e << YAML::Key << "deformation" << YAML::Value
      << enumName(kDeformationModelNames, c.solidModel.deformation);
    e << YAML::Key << "edge_differences" << YAML::Value
      << enumName(kEdgeDifferencesNames, c.solidModel.edgeDifferences);
    e << YAML::EndMap;

    if (c.contact.enabled) {
        e << YAML::Key << "contact" << YAML::Value << YAML::BeginMap;
        e << YAML::Key << "range" << YAML::Value;
        emitNumber(e, c.contact.range);
        e << YAML::Key << "stiffness" << YAML::Value;
        emitNumber(e, c.contact.stiffness);
        e << YAML::Key << "walls" << YAML::Value << enumName(kWallContactNames, c.contact.walls);
        e << YAML::EndMap;
    }

    e << YAML::Key << "initial" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "velocity" << YAML::Value
      << enumName(kInitialVelocityNames, c.initial.velocity);
    e << YAML::Key << "amplitude" << YAML::Value;
    emitNumber(e, c.initial.amplitude);
    e << YAML::Key << "wavenumber" << YAML::Value;
    emitNumber(e, c.initial.wavenumber);
    e << YAML::EndMap;

    e << YAML::Key << "poisson" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "solver" << YAML::Value
      << enumName(kPoissonSolverKindNames, c.poisson.solver);
    e << YAML::Key << "tolerance" << YAML::Value;
    emitNumber(e, c.poisson.tolerance);
    e << YAML::Key << "max_iterations" << YAML::Value << c.poisson.maxIterations;
    e << YAML::Key << "sor_omega" << YAML::Value;
    emitNumber(e, c.poisson.sorOmega);
    e << YAML::Key << "multigrid_sweeps" << YAML::Value << c.poisson.multigridSweeps;
    e << YAML::Key << "multigrid_omega" << YAML::Value;
    emitNumber(e, c.poisson.multigridOmega);
    e << YAML::EndMap;

    e << YAML::Key << "output" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "directory" << YAML::Value << c.output.directory;
    e << YAML::Key << "every_steps" << YAML::Value << c.output.everySteps;
    e << YAML::Key << "every_time" << YAML::Value;
    emitNumber(e, c.output.everyTime);
    e << YAML::Key << "fields" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (const std::string& f : c.output.fields) {
        e << f;
    }
    e << YAML::EndSeq;
    e << YAML::Key << "overwrite" << YAML::Value << c.output.overwrite;
    e << YAML::EndMap;

    e << YAML::Key << "checkpoint" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "every_steps" << YAML::Value << c.checkpoint.everySteps;
    e << YAML::Key << "every_time" << YAML::Value;
    emitNumber(e, c.checkpoint.everyTime);
    e << YAML::Key << "every_minutes" << YAML::Value;
    emitNumber(e, c.checkpoint.everyMinutes);
    e << YAML::Key << "keep" << YAML::Value << c.checkpoint.keep;
    e << YAML::EndMap;

    e << YAML::Key << "monitors" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "every_steps" << YAML::Value << c.monitors.everySteps;
    e << YAML::Key << "progress_every" << YAML::Value << c.monitors.progressEvery;
    e << YAML::Key << "stress_roughness" << YAML::Value << c.monitors.stressRoughness;
    e << YAML::EndMap;

    e << YAML::Key << "partition" << YAML::Value << YAML::BeginMap;
    e << YAML::Key << "rebalance_every" << YAML::Value << c.partition.rebalanceEvery;
    e << YAML::Key << "rebalance_threshold" << YAML::Value;
    emitNumber(e, c.partition.rebalanceThreshold);
    e << YAML::EndMap;

    e << YAML::EndMap;
    return std::string(e.c_str()) + "\n";
}

namespace {

void collectDifferences(const YAML::Node& a, const YAML::Node& b, const std::string& path,
                        std::vector<std::string>& out) {
    const std::string prefix = path.empty() ? "" : path + ".";
    if (a.IsMap() && b.IsMap()) {
        for (const auto& entry : a) {
            const std::string key = entry.first.as<std::string>();
            collectDifferences(entry.second, b[key], prefix + key, out);
        }
        for (const auto& entry : b) {
            const std::string key = entry.first.as<std::string>();
            if (!a[key]) {
                out.push_back(prefix + key);
            }
        }
    } else if (a.IsSequence() && b.IsSequence() && a.size() == b.size()) {
        for (std::size_t n = 0; n < a.size(); ++n) {
            collectDifferences(a[n], b[n], prefix + std::to_string(n), out);
        }
    } else if (YAML::Dump(a) != YAML::Dump(b)) {
        out.push_back(path);
    }
}

} // namespace

std::vector<std::string> differingKeys(const CaseConfig& a, const CaseConfig& b) {
    std::vector<std::string> out;
    collectDifferences(YAML::Load(toYaml(a)), YAML::Load(toYaml(b)), "", out);
    return out;
}

} // namespace cubefsi
