// The name tables beside the case enums (core/base/EnumNames.hpp): each names
// every enumerator once, with unique names that map back to their values, and
// the case reader and toYaml use exactly those names. Built with
// -Werror=switch: an enumerator added without a case in its isEnumerator
// below does not compile, and one added there without a name in its table
// fails "every enumerator has a name".
#include "core/state/BodyPacking.hpp"
#include "core/state/CaseParameters.hpp"
#include "cube/FaceType.hpp"
#include "io/CaseConfig.hpp"
#include "io/CaseReader.hpp"

#include <catch2/catch.hpp>

#include <cstddef>
#include <string>

using namespace cubefsi;

namespace {

// Whether v is an enumerator of its enum, by an exhaustive switch.
bool isEnumerator(ViscousIntegration v) {
    switch (v) {
    case ViscousIntegration::Explicit:
    case ViscousIntegration::CrankNicolson:
        return true;
    }
    return false;
}

bool isEnumerator(FaceType v) {
    switch (v) {
    case FaceType::Wall:
    case FaceType::Slip:
    case FaceType::Periodic:
    case FaceType::Inflow:
    case FaceType::Outflow:
        return true;
    }
    return false;
}

bool isEnumerator(ShapeKind v) {
    switch (v) {
    case ShapeKind::Circle:
    case ShapeKind::Sphere:
    case ShapeKind::Rectangle:
    case ShapeKind::Box:
    case ShapeKind::Slab:
    case ShapeKind::Union:
    case ShapeKind::Difference:
        return true;
    }
    return false;
}

bool isEnumerator(PackArrangement v) {
    switch (v) {
    case PackArrangement::Lattice:
    case PackArrangement::Random:
        return true;
    }
    return false;
}

bool isEnumerator(ParticleVelocity v) {
    switch (v) {
    case ParticleVelocity::Face:
    case ParticleVelocity::Cell:
    case ParticleVelocity::SolidFace:
        return true;
    }
    return false;
}

bool isEnumerator(EdgeDifferences v) {
    switch (v) {
    case EdgeDifferences::OneSided:
    case EdgeDifferences::Extend:
        return true;
    }
    return false;
}

bool isEnumerator(WallContact v) {
    switch (v) {
    case WallContact::Particles:
    case WallContact::Cells:
        return true;
    }
    return false;
}

bool isEnumerator(VolumeFractionKernel v) {
    switch (v) {
    case VolumeFractionKernel::Quadratic:
    case VolumeFractionKernel::Tent:
        return true;
    }
    return false;
}

bool isEnumerator(StressTransfer v) {
    switch (v) {
    case StressTransfer::Cells:
    case StressTransfer::Faces:
        return true;
    }
    return false;
}

bool isEnumerator(DeformationModel v) {
    switch (v) {
    case DeformationModel::ReferenceMap:
    case DeformationModel::VelocityGradient:
        return true;
    }
    return false;
}

bool isEnumerator(InitialVelocity v) {
    switch (v) {
    case InitialVelocity::Rest:
    case InitialVelocity::TaylorGreen:
    case InitialVelocity::EthierSteinman:
        return true;
    }
    return false;
}

bool isEnumerator(PoissonSolverKind v) {
    switch (v) {
    case PoissonSolverKind::RbSor:
    case PoissonSolverKind::Multigrid:
    case PoissonSolverKind::MgCg:
        return true;
    }
    return false;
}

// The enums are numbered from 0 (no enumerator is given a value), so every
// enumerator is below this.
constexpr int kEnumeratorBound = 64;

template <class E, std::size_t N> void checkTable(const EnumName<E> (&names)[N]) {
    for (std::size_t i = 0; i < N; ++i) {
        const std::string name = names[i].name;
        INFO("entry " << i << " '" << name << "'");
        CHECK(!name.empty());
        CHECK(isEnumerator(names[i].value));
        // Each name maps back to its value, and each value to its name.
        REQUIRE(enumValue(names, name).has_value());
        CHECK(*enumValue(names, name) == names[i].value);
        CHECK(enumName(names, names[i].value) == name);
        for (std::size_t j = i + 1; j < N; ++j) {
            CHECK(name != names[j].name);
            CHECK(names[i].value != names[j].value);
        }
    }
    for (int i = 0; i < kEnumeratorBound; ++i) {
        const E value = static_cast<E>(i);
        if (isEnumerator(value)) {
            INFO("enumerator " << i);
            CHECK(std::string(enumName(names, value)) != "?");
        }
    }
    CHECK(!isEnumerator(static_cast<E>(kEnumeratorBound)));
    CHECK_FALSE(enumValue(names, "no such name").has_value());
    CHECK(joinedEnumNames(names) == joinNames(enumNameList(names)));
}

const std::string kBase2d = "name: t\n"
                            "domain:\n"
                            "  dimension: 2\n"
                            "mesh:\n"
                            "  cubes: [2, 2]\n"
                            "  cells_per_cube: 8\n"
                            "fluid:\n"
                            "  viscosity: 0.01\n"
                            "time:\n"
                            "  end: 1\n"
                            "  dt: 0.001\n"
                            "contact:\n"
                            "  range: 1\n";

} // namespace

TEST_CASE("every enum name table names each enumerator once, and its names map back") {
    checkTable(kViscousIntegrationNames);
    checkTable(kFaceTypeNames);
    checkTable(kShapeKindNames);
    checkTable(kPackArrangementNames);
    checkTable(kParticleVelocityNames);
    checkTable(kEdgeDifferencesNames);
    checkTable(kWallContactNames);
    checkTable(kVolumeFractionKernelNames);
    checkTable(kStressTransferNames);
    checkTable(kDeformationModelNames);
    checkTable(kInitialVelocityNames);
    checkTable(kPoissonSolverKindNames);
}

TEST_CASE("the case reader takes every name of a table and toYaml writes it back") {
    // Each name set at `path` reads back to its value and is what toYaml writes there.
    auto roundTrip = [](const std::string& path, const auto& names, auto member) {
        for (const auto& n : names) {
            INFO(path << " = " << n.name);
            const CaseConfig c = parseCase(kBase2d, "t.yaml", {parseOverride(path + "=" + n.name)});
            CHECK(member(c) == n.value);
            const std::string leaf = path.substr(path.rfind('.') + 1);
            CHECK(toYaml(c).find(leaf + ": " + n.name + "\n") != std::string::npos);
        }
    };
    roundTrip("fluid.viscous_time_integration", kViscousIntegrationNames,
              [](const CaseConfig& c) { return c.fluid.viscousIntegration; });
    roundTrip("solid_model.particle_velocity", kParticleVelocityNames,
              [](const CaseConfig& c) { return c.solidModel.particleVelocity; });
    roundTrip("solid_model.volume_fraction_kernel", kVolumeFractionKernelNames,
              [](const CaseConfig& c) { return c.solidModel.volumeFractionKernel; });
    roundTrip("solid_model.stress_transfer", kStressTransferNames,
              [](const CaseConfig& c) { return c.solidModel.stressTransfer; });
    roundTrip("solid_model.deformation", kDeformationModelNames,
              [](const CaseConfig& c) { return c.solidModel.deformation; });
    roundTrip("solid_model.edge_differences", kEdgeDifferencesNames,
              [](const CaseConfig& c) { return c.solidModel.edgeDifferences; });
    roundTrip("contact.walls", kWallContactNames,
              [](const CaseConfig& c) { return c.contact.walls; });
    roundTrip("initial.velocity", kInitialVelocityNames,
              [](const CaseConfig& c) { return c.initial.velocity; });
    roundTrip("poisson.solver", kPoissonSolverKindNames,
              [](const CaseConfig& c) { return c.poisson.solver; });
}

TEST_CASE("an unknown name is refused with the table's names, in table order") {
    try {
        parseCase(kBase2d, "t.yaml", {parseOverride("solid_model.stress_transfer=cels")});
        FAIL("no error");
    } catch (const std::exception& e) {
        CHECK(std::string(e.what()) ==
              "t.yaml: --set solid_model.stress_transfer: unknown value 'cels' (did you "
              "mean 'cells'?); allowed: " +
                  joinedEnumNames(kStressTransferNames));
    }
}
