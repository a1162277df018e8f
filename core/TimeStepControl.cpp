#include "core/TimeStepControl.hpp"

#include "core/base/Error.hpp"
#include "core/fluid/ExactSolutions.hpp"
#include "core/solid/Materials.hpp"
#include "core/state/CellLocation.hpp"
#include "cube/CellLoops.hpp"

#include <algorithm>
#include <array>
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
    Real maxNu =
        0.0; // explicit: max mu / rho; crank_nicolson: max |mu_L - mu_R| / min rho over faces
    forEachOwnedCube(state.grid(), state.partition(), [&](const OwnedCube& cube) {
        const ConstFieldView rho = state.density.view(cube.local);
        const ConstFieldView mu = state.viscosity.view(cube.local);
        for (int k = 0; k < L.nz(); ++k) {
            for (int j = 0; j < L.n; ++j) {
                for (int i = 0; i < L.n; ++i) {
                    Real speed = 0.0;
                    for (int a = 0; a < L.dim; ++a) {
                        speed += std::abs(state.velocity.view(cube.local, a)(i, j, k));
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
    });
    maxSpeed = std::max(comm.max(maxSpeed), static_cast<Real>(boundarySpeed));
    maxNu = comm.max(maxNu);
    TimeStepLimits limits;
    limits.advective = maxSpeed > 0.0 ? h / maxSpeed : 0.0;
    const double factor = implicit ? L.dim - 1 : 4.0 * (L.dim + 1);
    // factor * maxNu can overflow to inf, which would read as "no limit".
    const double denominator = factor * maxNu;
    limits.viscous = maxNu <= 0.0                 ? 0.0
                     : std::isfinite(denominator) ? h * h / denominator
                                                  : h * h / factor / maxNu;
    limits.elastic = waveSpeed > 0.0 ? h / waveSpeed : 0.0;
    return limits;
}

namespace {

// sum_a |u_b,a| of a wall or inflow face (0 for other faces).
double faceSpeed(const CaseConfig& config, int f) {
    const FaceConfig& face = config.boundary.faces[static_cast<std::size_t>(f)];
    if (face.type != FaceType::Wall && face.type != FaceType::Inflow) {
        return 0.0;
    }
    double sum = 0.0;
    for (int a = 0; a < config.domain.dimension; ++a) {
        sum += std::abs(face.velocity[static_cast<std::size_t>(a)]);
    }
    return sum;
}

// max sum_a |u_a| of the initial velocity over (a lattice of) the cell centres.
double initialSpeed(const CaseConfig& config) {
    if (config.initial.velocity == InitialVelocity::Rest) {
        return 0.0;
    }
    const int dim = config.domain.dimension;
    const double h = config.dx();
    std::array<long long, 3> cells{1, 1, 1};
    std::array<long long, 3> stride{1, 1, 1};
    for (int a = 0; a < dim; ++a) {
        const auto ua = static_cast<std::size_t>(a);
        cells[ua] = static_cast<long long>(config.mesh.cubes[ua]) * config.mesh.cellsPerCube;
        stride[ua] = std::max(1LL, (cells[ua] - 1) / 128);
    }
    auto centre = [&](int a, long long i) {
        return config.domain.lo[static_cast<std::size_t>(a)] + (static_cast<double>(i) + 0.5) * h;
    };
    double speed = 0.0;
    for (long long k = 0; k < cells[2]; k += stride[2]) {
        for (long long j = 0; j < cells[1]; j += stride[1]) {
            for (long long i = 0; i < cells[0]; i += stride[0]) {
                const Vec3 x(centre(0, i), centre(1, j), dim == 3 ? centre(2, k) : 0.0);
                const Vec3 u = exactVelocity(config, x, 0.0);
                double sum = 0.0;
                for (int a = 0; a < dim; ++a) {
                    sum += std::abs(u[a]);
                }
                speed = std::max(speed, sum);
            }
        }
    }
    return speed;
}

} // namespace

double boundarySpeed(const CaseConfig& config) {
    double speed = 0.0;
    for (int f = 0; f < 2 * config.domain.dimension; ++f) {
        speed = std::max(speed, faceSpeed(config, f));
    }
    return speed;
}

InitialTimeStepLimits initialTimeStepLimits(const CaseConfig& config) {
    InitialTimeStepLimits out;
    const int dim = config.domain.dimension;
    const double h = config.dx();
    out.speed = initialSpeed(config);
    for (int f = 0; f < 2 * dim; ++f) {
        const double speed = faceSpeed(config, f);
        if (speed > out.speed) {
            out.speed = speed;
            out.speedFace = f;
        }
    }
    out.nu = config.fluid.viscosity / config.fluid.density;
    for (std::size_t b = 0; b < config.solids.size(); ++b) {
        const MaterialConfig& m = config.solids[b].material;
        const double nu =
            dampedSolidViscosity(m, config.solidModel.artificialViscosity, h) / m.density;
        if (nu > out.nu) {
            out.nu = nu;
            out.nuSolid = static_cast<int>(b);
        }
        const double c = elasticWaveSpeed(m);
        if (c > out.waveSpeed) {
            out.waveSpeed = c;
            out.waveSolid = static_cast<int>(b);
        }
    }
    // The same formulas as timeStepLimits.
    out.limits.advective = out.speed > 0.0 ? h / out.speed : 0.0;
    if (config.fluid.viscousIntegration == ViscousIntegration::Explicit && out.nu > 0.0) {
        out.limits.viscous = h * h / (4.0 * (dim + 1)) / out.nu;
    }
    out.limits.elastic = out.waveSpeed > 0.0 ? h / out.waveSpeed : 0.0;
    return out;
}

double nextTimeStep(const SimulationState& state, const CaseConfig& config, const Comm& comm,
                    double waveSpeed) {
    const TimeConfig& time = config.time;
    double dt = time.dt;
    if (time.mode == TimeStepMode::Cfl) {
        const TimeStepLimits limits = timeStepLimits(
            state, comm, waveSpeed, config.fluid.viscousIntegration, boundarySpeed(config));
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
        Real sum = std::isfinite(state.pressure.view(cube)(i, j, k))
                       ? 0.0
                       : std::numeric_limits<Real>::quiet_NaN();
        for (int a = 0; a < L.dim; ++a) {
            sum += std::abs(state.velocity.view(cube, a)(i, j, k));
        }
        return sum;
    };
    const CellLocation bad =
        findFirstCell(state.grid(), state.partition(), comm, [&](int cube, int i, int j, int k) {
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
