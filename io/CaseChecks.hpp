// CaseChecks: checks of a parsed case that look at several sections at once,
// run at the end of parseCase (so --dry-run reports them, and nothing is
// built or written before they pass):
//   - the solids' geometry: a body outside the domain, reaching through a
//     wall or across a periodic boundary it does not span, covering the whole
//     domain, or overlapping another body is an error;
//   - the time step: a fixed dt above the initial state's stability limit, a
//     run of more than kMaxSteps steps, or a diffusion number beyond
//     kMaxDiffusionNumber is an error.
// Errors are located InputErrors naming the key that causes them. Local and
// deterministic, like the rest of parsing.
#pragma once

#include "core/state/CaseParameters.hpp"
#include "io/CaseReader.hpp"

#include <string>
#include <vector>

namespace cubefsi {

// More steps than this is not a run that will finish: at tens of
// microseconds for a step of the smallest mesh (4^2 cells) 1e12 steps take
// years. It is also well below the ~1e15 steps up to which t + n dt stays
// exact in double precision.
constexpr double kMaxSteps = 1e12;

// mu dt / (rho h^2) at most this. crank_nicolson is stable for any value,
// but the Helmholtz operator 1 + theta dt nu L then carries the step's
// inertia (the 1) at 1e-12 of its diagonal: with double precision's 2e-16
// that still keeps about three digits of it; beyond, the step stops being a
// time step, and at the magnitudes that reach it (mu = 1e308) products
// overflow to inf.
constexpr double kMaxDiffusionNumber = 1e12;

// `root` reads the whole case (parseCase's top-level reader).
void checkSolidGeometry(NodeReader& root, const CaseConfig& config);
void checkTimeStep(NodeReader& root, const CaseConfig& config);

// What is suspicious but can work, one line each without location: a body
// closer than 2 cells to a wall or to another body.
std::vector<std::string> solidGeometryWarnings(const CaseConfig& config);

} // namespace cubefsi
