#include "io/CaseReference.hpp"

#include "core/base/Error.hpp"
#include "io/CaseConfig.hpp"

#include <algorithm>
#include <sstream>

namespace cubefsi {

// The meanings live in this one table rather than as a description argument
// at each get() in io/CaseConfig.cpp: the schema code stays about reading and
// checking values, a meaning reads as part of the document it belongs to, and
// the table can be checked both ways (every key has a meaning, every meaning
// names a key), which a description at the call site cannot be for the
// second. Keep each meaning to what a user needs to choose the value.
const std::vector<std::pair<std::string, std::string>>& caseKeyMeanings() {
    static const std::vector<std::pair<std::string, std::string>> meanings{
        {"name", "Name of the case. A checkpoint stores it: a restart refuses a checkpoint of "
                 "another name."},

        {"domain", "The box that the mesh fills."},
        {"domain.dimension",
         "2 for a 2D case, 3 for a 3D case; decides the length of every list of coordinates."},
        {"domain.lo", "Lower corner of the box. In 2D a third (z) entry is ignored."},
        {"domain.hi",
         "Upper corner of the box, above `lo` on every axis. In 2D a third (z) entry is ignored."},

        {"mesh", "The cube mesh: the box is split into equal cubes of N x N (x N) cells."},
        {"mesh.cubes", "Cubes per direction; in 2D the z entry must be 1. The cells must be cubic: "
                       "(hi - lo) / (cubes * cells_per_cube) equal on every axis."},
        {"mesh.cells_per_cube", "N, the cells per cube edge: a power of two from 4 to 64."},

        {"fluid", "The fluid filling the box outside the solids."},
        {"fluid.density", "Fluid density."},
        {"fluid.viscosity", "Dynamic viscosity of the fluid (0 for inviscid)."},
        {"fluid.gravity", "Body force per unit mass, e.g. [0, -9.81]."},
        {"fluid.viscous_time_integration", "`crank_nicolson`: the face-normal part of the viscous "
                                           "stress implicit (no viscous time-step bound where "
                                           "the viscosity is uniform); `explicit`: all of it "
                                           "explicit (AB2), under the viscous time-step bound."},
        {"fluid.viscous_tolerance",
         "Relative residual at which the implicit (crank_nicolson) viscous solves stop."},

        {"boundary",
         "The boundary conditions of the box faces; a face not given is a no-slip wall at rest."},
        {"boundary.<face>", "The condition on one face of the box."},
        {"boundary.<face>.type", "`wall`: no-slip (moving tangentially with `velocity`); `slip`: "
                                 "no flow through, no friction; "
                                 "`periodic`: wrapped to the opposite face (set on both faces of "
                                 "the axis); `inflow`: given `velocity`; "
                                 "`outflow`: zero gradient."},
        {"boundary.<face>.velocity", "Velocity of a wall (its normal component must be 0) or of an "
                                     "inflow. Only for wall and inflow faces."},
        {"boundary.<face>.profile", "`exact`: the velocity of the exact solution of `initial` at "
                                    "time t (verification cases); `constant`: "
                                    "`velocity`. Only for wall and inflow faces."},
        {"boundary.<face>.oscillation",
         "Angular frequency omega: the face velocity becomes "
         "velocity * sin(omega t) (none: constant). Only for wall and inflow "
         "faces, not with profile exact."},

        {"solids[]", "The solid bodies, one map each (none by default)."},
        {"solids[].name", "Name of the body in monitors and output; unique among the solids."},
        {"solids[].shape", "The region the body occupies at t = 0."},
        {"solids[].shape.type", "`circle` (2D) / `sphere` (3D): center and radius; `rectangle` "
                                "(2D) / `box` (3D): lo and hi corners; "
                                "`slab`: the layer from <= axis coordinate <= to; `union` / "
                                "`difference`: of a list of shapes "
                                "(difference: the first minus the rest)."},
        {"solids[].shape.center", "Centre of the circle or sphere."},
        {"solids[].shape.radius", "Radius of the circle or sphere."},
        {"solids[].shape.lo", "Lower corner of the rectangle or box."},
        {"solids[].shape.hi", "Upper corner of the rectangle or box, above `lo` on every axis."},
        {"solids[].shape.axis", "Normal axis of the slab (z only in 3D)."},
        {"solids[].shape.from", "Lower bound of the slab along `axis`."},
        {"solids[].shape.to", "Upper bound of the slab along `axis`, above `from`."},
        {"solids[].shape.of",
         "The shapes combined, each a map with the keys of a shape (`type`, ...)."},
        {"solids[].material", "The neo-Hookean material of the body."},
        {"solids[].material.density", "Solid density."},
        {"solids[].material.shear_modulus", "Shear modulus G."},
        {"solids[].material.viscosity",
         "Dynamic viscosity of the solid (Kelvin-Voigt damping), besides "
         "solid_model.artificial_viscosity."},
        {"solids[].particles_per_cell", "Marker particles per cell and direction at t = 0; a "
                                        "single integer sets every direction (z is 1 in "
                                        "2D)."},
        {"solids[].velocity", "Initial velocity of the body."},
        {"solids[].pack",
         "Repeats the body (a circle or sphere) as many equal bodies, named <name>0, "
         "<name>1, ..., at the centres of a lattice or a random packing in a region; the "
         "shape's center is replaced (docs/running.md, \"Many bodies\")."},
        {"solids[].pack.arrangement",
         "`lattice`: evenly spread lattice points; `random`: random sequential "
         "addition (reproducible from the seed)."},
        {"solids[].pack.count", "How many bodies (give this or volume_fraction)."},
        {"solids[].pack.volume_fraction",
         "The bodies' share of the region's volume: sets the count."},
        {"solids[].pack.region", "The box the bodies are placed in (default: the domain)."},
        {"solids[].pack.region.lo", "Low corner of the region."},
        {"solids[].pack.region.hi", "High corner of the region."},
        {"solids[].pack.min_gap",
         "Smallest surface gap, in cells, between two bodies and to the region's faces "
         "(half of it there)."},
        {"solids[].pack.seed", "Seed of the random packing."},

        {"solid_model", "How the solids are coupled to the mesh (the same for every body)."},
        {"solid_model.particle_velocity",
         "`face`: each particle velocity component interpolated from the divergence-free face "
         "velocities; "
         "`cell`: from the cell-centred velocity; `solid_face`: as `face`, each face's weight "
         "scaled by "
         "its solid fraction (a surface particle moves with the solid side of its stencil; "
         "docs/method.md)."},
        {"solid_model.artificial_viscosity",
         "alpha of the numerical damping: each body's viscosity gains alpha rho_s c_s h, c_s = "
         "sqrt(G / rho_s)."},
        {"solid_model.volume_fraction_kernel", "Kernel that deposits the particles' volume "
                                               "fraction: the quadratic B-spline or the tent."},
        {"solid_model.stress_transfer",
         "`cells`: the particle stress deposited at cell centres, the force its central divergence "
         "(conserves "
         "energy far better); `faces`: deposited at each face family directly."},
        {"contact", "Short-range repulsion between bodies and between a body and a wall; off when "
                    "absent (docs/method.md, \"Contact\")."},
        {"contact.range",
         "Distance, in cells, from surface to surface within which particles repel."},
        {"contact.stiffness",
         "Strength of the repulsion relative to the bodies' shear modulus: a particle "
         "pair at zero gap pushes with stiffness G s^(d-1), s the particle spacing."},
        {"contact.walls",
         "Where the wall contact is evaluated: `particles` (each particle near a wall pushes) or "
         "`cells` (each cell of the rows within the range pushes with its solid fraction; "
         "docs/method.md, \"Contact\")."},
        {"solid_model.deformation",
         "`reference_map`: F from the particles' reference map, F^-1 = dX/dx at the cells "
         "(the method); `velocity_gradient`: each particle carries B and advances "
         "dB/dt = L B + B L^T with the mesh's velocity gradient L (the earlier "
         "marker-particle model, for comparison; docs/method.md)."},
        {"solid_model.edge_differences",
         "Where a cell of a body has a valid neighbour on one side only along an axis: `one_sided` "
         "differences X there; `extend` leaves the cell to the extension of F from the interior "
         "(docs/method.md)."},

        {"initial", "The fluid's initial velocity."},
        {"initial.velocity",
         "`rest`, `taylor_green` (2D vortices, u = -A cos(kx) sin(ky), v = A sin(kx) cos(ky)) or "
         "`ethier_steinman` (the 3D Beltrami flow with a = A, d = k)."},
        {"initial.amplitude", "A of taylor_green, a of ethier_steinman."},
        {"initial.wavenumber", "k of taylor_green, d of ethier_steinman."},

        {"time", "Time stepping: give exactly one of `dt` (fixed step) and `cfl` (adaptive step)."},
        {"time.end", "Simulated time at which the run ends."},
        {"time.dt", "Fixed time step (or give cfl); it must respect the stability bounds (the run "
                    "refuses one above them)."},
        {"time.cfl", "Adaptive step (or give dt): this fraction of the largest stable step, "
                     "recomputed every step."},
        {"time.max_dt", "With cfl: upper bound of the step (0: none)."},
        {"time.max_steps", "Stop after this many steps, before time.end if need be (0: no limit)."},
        {"time.walltime_limit",
         "Wall seconds after which the run writes a checkpoint and stops with exit 0 (0: none)."},

        {"poisson", "The pressure Poisson solver."},
        {"poisson.solver",
         "`multigrid` (V-cycles), `mgcg` (CG preconditioned by a V-cycle) or `rbsor` (red-black "
         "SOR)."},
        {"poisson.tolerance", "Relative residual at which the solve stops."},
        {"poisson.max_iterations",
         "Iterations (V-cycles, CG or SOR sweeps) after which a solve counts as failed."},
        {"poisson.sor_omega", "Relaxation factor of rbsor; 0 chooses the optimal one."},
        {"poisson.multigrid_sweeps",
         "Red-black smoothing sweeps before and after each coarse correction."},
        {"poisson.multigrid_omega", "Relaxation factor of the multigrid smoother."},

        {"output", "Where the run writes, and the ParaView snapshots (docs/output.md)."},
        {"output.directory",
         "Folder of monitors.csv, snapshots and checkpoints; created if missing."},
        {"output.every_steps", "A snapshot every this many steps (0: off)."},
        {"output.every_time", "A snapshot every this much simulated time (0: off)."},
        {"output.fields",
         "What a snapshot holds: cell fields and, with `particles`, the particles."},
        {"output.overwrite", "Allow a new run in a folder that holds a previous run's files (which "
                             "are removed first)."},

        {"checkpoint",
         "Checkpoints for restart (docs/running.md); written also at the end when any every_* "
         "is set."},
        {"checkpoint.every_steps", "A checkpoint every this many steps (0: off)."},
        {"checkpoint.every_time", "A checkpoint every this much simulated time (0: off)."},
        {"checkpoint.every_minutes", "A checkpoint every this many wall-clock minutes (0: off)."},
        {"checkpoint.keep", "How many of the newest checkpoints are kept."},

        {"monitors", "monitors.csv and the progress lines (docs/output.md)."},
        {"monitors.every_steps", "A row of monitors.csv every this many steps."},
        {"monitors.progress_every", "A progress line every this many steps (none with --quiet)."},
        {"monitors.stress_roughness",
         "Adds the columns stress_roughness_interface and stress_roughness_interior (the particle "
         "stress against its local mean, near the bodies' boundaries and inside; docs/method.md, "
         "\"Stress quality\"); costs a deposit and an interpolation per row."},

        {"partition", "Moving whole cubes between ranks as the bodies move."},
        {"partition.rebalance_every",
         "Check the particle imbalance every this many steps (0: never)."},
        {"partition.rebalance_threshold",
         "Repartition when the particle imbalance (max over ranks / mean - 1) is above this."},
    };
    return meanings;
}

namespace {

std::string topLevel(const std::string& path) {
    return path.substr(0, path.find_first_of(".["));
}

// A table cell: one line, no unescaped column separator.
std::string cell(const std::string& text) {
    std::string out;
    for (char ch : text) {
        if (ch == '|') {
            out += "\\|";
        } else if (ch == '\n') {
            out += ' ';
        } else {
            out += ch;
        }
    }
    return out;
}

std::string code(const std::string& text) {
    return text.empty() ? "" : "`" + text + "`";
}

} // namespace

std::string renderCaseReference(const std::vector<SchemaKey>& keys,
                                const std::vector<std::pair<std::string, std::string>>& meanings) {
    auto meaningOf = [&](const std::string& path) -> const std::string* {
        for (const auto& [key, meaning] : meanings) {
            if (key == path) {
                return &meaning;
            }
        }
        return nullptr;
    };
    std::vector<std::string> missing, unused;
    for (const SchemaKey& k : keys) {
        const std::string* meaning = meaningOf(k.path);
        if (meaning == nullptr || meaning->empty()) {
            missing.push_back(k.path);
        }
    }
    for (const auto& entry : meanings) {
        const bool known = std::any_of(keys.begin(), keys.end(),
                                       [&](const SchemaKey& k) { return k.path == entry.first; });
        if (!known) {
            unused.push_back(entry.first);
        }
    }
    if (!missing.empty() || !unused.empty()) {
        std::string message = "case reference: ";
        if (!missing.empty()) {
            message += "no meaning for " + joinNames(missing) +
                       " (add it to caseKeyMeanings in io/CaseReference.cpp)";
        }
        if (!unused.empty()) {
            message += std::string(missing.empty() ? "" : "; ") +
                       "meanings of no key: " + joinNames(unused) +
                       " (the schema does not ask for them)";
        }
        throw InternalError(message);
    }

    std::ostringstream out;
    out << "# Case file reference\n\n"
           "Every key of a case file (YAML), generated by `cubefsi --case-reference` from the code "
           "that reads a\n"
           "case (io/CaseConfig.cpp) and the meanings in io/CaseReference.cpp. Do not edit this "
           "file:\n"
           "`ctest -R case_reference` fails when it differs from the generated text. Regenerate it "
           "with\n\n"
           "    build/app/cubefsi --case-reference > docs/case-reference.md\n\n"
           "`solids[]` stands for each entry of the list `solids`, `boundary.<face>` for each "
           "face.\n"
           "A list of 2 or 3 numbers is (x, y) when `domain.dimension` is 2 and (x, y, z) when it "
           "is 3;\n"
           "defaults are shown with three entries. A key not listed is refused (exit 2, naming the "
           "closest\n"
           "key); any key can be set on the command line, e.g. `--set fluid.viscosity=0.01` or\n"
           "`--set solids.0.material.shear_modulus=0.2` (docs/running.md).\n";
    std::string group;
    for (const SchemaKey& k : keys) {
        if (topLevel(k.path) != group) {
            group = topLevel(k.path);
            out << "\n## " << code(group) << "\n\n"
                << "| Key | Type | Default | Allowed | Meaning |\n"
                << "|---|---|---|---|---|\n";
        }
        const std::string defaultText = k.required               ? "required"
                                        : k.type == "map"        ? ""
                                        : k.defaultValue.empty() ? "none"
                                                                 : code(k.defaultValue);
        std::string meaning = *meaningOf(k.path);
        if (!k.onlyWhen.empty()) {
            meaning += " Only when " + k.onlyWhen + ".";
        }
        out << "| " << cell(code(k.path)) << " | " << cell(k.type) << " | " << cell(defaultText)
            << " | " << cell(k.allowed) << " | " << cell(meaning) << " |\n";
    }
    return out.str();
}

std::string caseReferenceMarkdown() {
    return renderCaseReference(caseSchema(), caseKeyMeanings());
}

} // namespace cubefsi
