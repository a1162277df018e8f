#include "core/TimeStepControl.hpp"

#include "core/base/Error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace cubefsi {

TimeStepLimits timeStepLimits(const SimulationState& state, const Comm& comm, double waveSpeed,
                              ViscousIntegration viscous) {
    const CubeLayout& L = state.layout();
    const Real h = state.grid().dx();
    Real maxSpeed = 0.0;   // max sum_a |u_a|
    Real maxNu = 0.0;      // max mu / rho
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
                    maxNu = std::max(maxNu, mu(i, j, k) / rho(i, j, k));
                }
            }
        }
    }
    maxSpeed = comm.max(maxSpeed);
    maxNu = comm.max(maxNu);
    TimeStepLimits limits;
    limits.advective = maxSpeed > 0.0 ? h / maxSpeed : 0.0;
    const double explicitPart = viscous == ViscousIntegration::Explicit ? 4.0 * (L.dim + 1) : L.dim - 1;
    limits.viscous = maxNu > 0.0 ? h * h / (explicitPart * maxNu) : 0.0;
    limits.elastic = waveSpeed > 0.0 ? h / waveSpeed : 0.0;
    return limits;
}

double nextTimeStep(const SimulationState& state, const CaseConfig& config, const Comm& comm, double waveSpeed) {
    const TimeConfig& time = config.time;
    double dt = time.dt;
    if (time.mode == TimeStepMode::Cfl) {
        const TimeStepLimits limits = timeStepLimits(state, comm, waveSpeed, config.fluid.viscousIntegration);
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
    // First bad cell on this rank: what went wrong, and where.
    int badCube = -1;
    int bad[3] = {0, 0, 0};
    std::string what;
    for (int cube = 0; cube < state.partition().numMyCubes() && badCube < 0; ++cube) {
        const ConstFieldView p = state.pressure.view(cube);
        for (int k = 0; k < L.nz() && badCube < 0; ++k) {
            for (int j = 0; j < L.n && badCube < 0; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    Real speed = 0.0;
                    bool finite = std::isfinite(p(i, j, k));
                    for (int a = 0; a < L.dim; ++a) {
                        const Real v = state.velocity.view(cube, a)(i, j, k);
                        finite = finite && std::isfinite(v);
                        speed += std::abs(v);
                    }
                    const Real cfl = speed * dt / h;
                    if (!finite || cfl > 1.0) {
                        badCube = state.partition().myCubes()[static_cast<std::size_t>(cube)];
                        bad[0] = i;
                        bad[1] = j;
                        bad[2] = k;
                        std::ostringstream s;
                        s.precision(4);
                        if (!finite) {
                            s << "non-finite velocity or pressure";
                        } else {
                            s << "advective CFL number " << cfl << " > 1";
                        }
                        what = s.str();
                        break;
                    }
                }
            }
        }
    }
    // The lowest rank with a problem reports it.
    struct {
        int flag;
        int rank;
    } mine{badCube >= 0 ? 0 : 1, comm.rank()}, first{};
    MPI_Allreduce(&mine, &first, 1, MPI_2INT, MPI_MINLOC, comm.raw());
    if (first.flag == 1) {
        return;
    }
    std::string message;
    if (comm.rank() == first.rank) {
        const Int3 origin = state.grid().cellOrigin(badCube);
        std::ostringstream s;
        s << what << " at step " << state.step << ", t = " << state.time << ", cube " << badCube
          << ", cell (" << bad[0] << ", " << bad[1];
        if (L.dim == 3) {
            s << ", " << bad[2];
        }
        s << ") of the cube = global cell (" << origin[0] + bad[0] << ", " << origin[1] + bad[1];
        if (L.dim == 3) {
            s << ", " << origin[2] + bad[2];
        }
        s << "), dt = " << dt << "; reduce time.dt or time.cfl";
        message = s.str();
    }
    comm.broadcast(message, first.rank);
    throw NumericalError(message);
}

} // namespace cubefsi
