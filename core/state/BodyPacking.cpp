#include "core/state/BodyPacking.hpp"

#include "core/base/Error.hpp"

#include <cmath>
#include <sstream>

namespace cubefsi {

namespace {

std::uint64_t splitmix(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// Uniform in [0, 1), 53 bits.
double uniform(std::uint64_t& state) {
    return static_cast<double>(splitmix(state) >> 11) * 0x1.0p-53;
}

std::string text(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

} // namespace

std::vector<Vec3> packCentres(const PackRequest& q) {
    const int d = q.dimension;
    // Where a centre may go: the region shrunk by r + minGap / 2.
    Vec3 lo = q.lo, hi = q.hi;
    const double margin = q.radius + 0.5 * q.minGap;
    for (int a = 0; a < d; ++a) {
        lo[a] += margin;
        hi[a] -= margin;
        if (hi[a] < lo[a]) {
            throw InputError("the region is too small for one body of radius " + text(q.radius));
        }
    }
    if (d == 2) {
        lo[2] = hi[2] = 0.0;
    }
    const double pitch = 2.0 * q.radius + q.minGap; // closest allowed centre distance
    std::vector<Vec3> centres;
    if (q.arrangement == PackArrangement::Lattice) {
        // The fewest lattice points per axis that fit, spread evenly over the region.
        int per[3] = {1, 1, 1};
        long long fit = 1;
        for (int a = 0; a < d; ++a) {
            per[a] = 1 + static_cast<int>(std::floor((hi[a] - lo[a]) / pitch + 1e-12));
            fit *= per[a];
        }
        if (fit < q.count) {
            throw InputError(std::to_string(q.count) +
                             " bodies do not fit on a lattice in the region (at most " +
                             std::to_string(fit) + " with radius " + text(q.radius) + " and gap " +
                             text(q.minGap) + ")");
        }
        // Shrink the lattice to the count, keeping its aspect close to the region's.
        while (true) {
            int best = -1;
            for (int a = 0; a < d; ++a) {
                long long without = fit / per[a] * (per[a] - 1);
                if (per[a] > 1 && without >= q.count && (best < 0 || per[a] > per[best])) {
                    best = a;
                }
            }
            if (best < 0) {
                break;
            }
            fit = fit / per[best] * (per[best] - 1);
            --per[best];
        }
        for (int k = 0; k < per[2] && static_cast<int>(centres.size()) < q.count; ++k) {
            for (int j = 0; j < per[1] && static_cast<int>(centres.size()) < q.count; ++j) {
                for (int i = 0; i < per[0] && static_cast<int>(centres.size()) < q.count; ++i) {
                    const int index[3] = {i, j, k};
                    Vec3 c = Vec3::Zero();
                    for (int a = 0; a < d; ++a) {
                        c[a] = per[a] == 1 ? 0.5 * (lo[a] + hi[a])
                                           : lo[a] + (hi[a] - lo[a]) * index[a] / (per[a] - 1);
                    }
                    centres.push_back(c);
                }
            }
        }
        return centres;
    }
    // Random sequential addition: uniform candidates, kept when no closer
    // than the pitch to every kept one.
    std::uint64_t state = q.seed;
    const long long attempts = 20000LL * q.count;
    for (long long n = 0; n < attempts && static_cast<int>(centres.size()) < q.count; ++n) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < d; ++a) {
            c[a] = lo[a] + (hi[a] - lo[a]) * uniform(state);
        }
        bool free = true;
        for (const Vec3& other : centres) {
            if ((other - c).squaredNorm() < pitch * pitch) {
                free = false;
                break;
            }
        }
        if (free) {
            centres.push_back(c);
        }
    }
    if (static_cast<int>(centres.size()) < q.count) {
        throw InputError(
            "random packing placed only " + std::to_string(centres.size()) + " of " +
            std::to_string(q.count) + " bodies in " + std::to_string(attempts) +
            " attempts (the volume fraction is too high for random sequential addition; use "
            "arrangement: lattice or fewer bodies)");
    }
    return centres;
}

} // namespace cubefsi
