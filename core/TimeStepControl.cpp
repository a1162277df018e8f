#include "core/TimeStepControl.hpp"

#include "core/CellLocation.hpp"
#include "core/base/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cubefsi {

TimeStepLimits timeStepLimits(const SimulationState& state, const Comm& comm, double waveSpeed,
                              ViscousIntegration viscous, double boundarySpeed) {
    const CubeLayout& L = state.layout();
    const Real h = state.grid().dx();
    const bool implicit = viscous == ViscousIntegration::CrankNicolson;
    Real maxSpeed = 0.0; // max sum_a |u_a|
    Real maxNu = 0.0;    // explicit: max mu / rho; crank_nicolson: max |mu_L - mu_R| / min rho over faces
    for (int cube = 0; cube < state.partition().numMyCubes(); ++cube) {
        const ConstFieldView rho = state.density.view(cube);
        const ConstFieldView mu = state.viscosity.view(cube);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    Real speed = 0.0;
                    for (int a = 0; a < L.dim; ++a) {
                        speed += std::abs(state.velocity.view(cube, a)(i, j, k));
                    }
                    maxSpeed = std::max(maxSpeed, speed);
                    if (!implicit) {
                        maxNu = std::max(maxNu, mu(i, j, k) / rho(i, j, k));
                        continue;
                    }
                    // The low face along each axis (the cube's faces 0..n-1;
                    // face n is the neighbour's face 0 or a boundary face,
                    // where the ghost mirror makes the jump zero).
                    for (int a = 0; a < L.dim; ++a) {
                        const Axis e(a);
                        const int li = i - e.di, lj = j - e.dj, lk = k - e.dk;
                        const Real jump = std::abs(mu(i, j, k) - mu(li, lj, lk)) /
                                          std::min(rho(i, j, k), rho(li, lj, lk));
                        maxNu = std::max(maxNu, jump);
                    }
                }
            }
        }
    }
    maxSpeed = std::max(comm.max(maxSpeed), static_cast<Real>(boundarySpeed));
    maxNu = comm.max(maxNu);
    TimeStepLimits limits;
    limits.advective = maxSpeed > 0.0 ? h / maxSpeed : 0.0;
    const double factor = implicit ? L.dim - 1 : 4.0 * (L.dim + 1);
    limits.viscous = maxNu > 0.0 ? h * h / (factor * maxNu) : 0.0;
    limits.elastic = waveSpeed > 0.0 ? h / waveSpeed : 0.0;
    return limits;
}

double boundarySpeed(const CaseConfig& config) {
    double speed = 0.0;
    for (int f = 0; f < 2 * config.domain.dimension; ++f) {
        const FaceConfig& face = config.boundary.faces[static_cast<std::size_t>(f)];
        if (face.type != FaceType::Wall && face.type != FaceType::Inflow) {
            continue;
        }
        double sum = 0.0;
        for (int a = 0; a < config.domain.dimension; ++a) {
            sum += std::abs(face.velocity[static_cast<std::size_t>(a)]);
        }
        speed = std::max(speed, sum);
    }
    return speed;
}

double nextTimeStep(const SimulationState& state, const CaseConfig& config, const Comm& comm, double waveSpeed) {
    const TimeConfig& time = config.time;
    double dt = time.dt;
    if (time.mode == TimeStepMode::Cfl) {
        const TimeStepLimits limits = timeStepLimits(state, comm, waveSpeed, config.fluid.viscousIntegration,
                                                     boundarySpeed(config));
        dt = std::numeric_limits<double>::infinity();
        for (double limit : {limits.advective, limits.viscous, limits.elastic}) {
            if (limit > 0.0) {
                dt = std::min(dt, time.cfl * limit);
            }
        }
        if (time.maxDt > 0.0) {
            dt = std::min(dt, time.maxDt);
        }
        if (!std::isfinite(dt)) {
            // Nothing moves and nothing diffuses: any step is stable.
            dt = time.maxDt > 0.0 ? time.maxDt : (time.end - state.time);
        }
    }
    const double remaining = time.end - state.time;
    // Land exactly on t_end instead of leaving a sliver of a step.
    if (dt >= remaining * (1.0 - 1e-12)) {
        dt = remaining;
    }
    return dt;
}

void checkHealth(const SimulationState& state, double dt, const Comm& comm) {
    const CubeLayout& L = state.layout();
    const Real h = state.grid().dx();
    // sum_a |u_a| at a cell, NaN when u or p is not finite there.
    auto speed = [&](int cube, int i, int j, int k) {
        Real sum = std::isfinite(state.pressure.view(cube)(i, j, k)) ? 0.0 : std::numeric_limits<Real>::quiet_NaN();
        for (int a = 0; a < L.dim; ++a) {
            sum += std::abs(state.velocity.view(cube, a)(i, j, k));
        }
        return sum;
    };
    const CellLocation bad = findFirstCell(state.grid(), state.partition(), comm, [&](int cube, int i, int j, int k) {
        const Real s = speed(cube, i, j, k);
        return !std::isfinite(s) || s * dt / h > 1.0;
    });
    if (!bad.found()) {
        return;
    }
    std::ostringstream s;
    s.precision(4);
    if (comm.rank() == bad.owner) {
        const Real v = speed(bad.localCube, bad.cell[0], bad.cell[1], bad.cell[2]);
        if (!std::isfinite(v)) {
            s << "non-finite velocity or pressure";
        } else {
            s << "advective CFL number " << v * dt / h << " > 1";
        }
    }
    std::string what = s.str();
    comm.broadcast(what, bad.owner);
    std::ostringstream message;
    message.precision(4);
    message << what << " at step " << state.step << ", t = " << state.time << ", "
            << describeCell(state.grid(), bad) << ", dt = " << dt << "; reduce time.dt or time.cfl";
    throw NumericalError(message.str());
}

} // namespace cubefsi
