#include "core/base/Comm.hpp"
#include "core/base/ExactSum.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

using namespace cubefsi;

TEST_CASE("Comm reductions and broadcast", "[base][mpi]") {
    const Comm comm;
    CHECK(comm.sum(1.0) == Approx(comm.size()));
    CHECK(comm.sum(static_cast<long long>(comm.rank())) == comm.size() * (comm.size() - 1) / 2);
    CHECK(comm.max(static_cast<double>(comm.rank())) == comm.size() - 1);
    CHECK(comm.min(static_cast<double>(comm.rank())) == 0.0);
    CHECK(comm.anyTrue(comm.rank() == comm.size() - 1));
    CHECK(!comm.allTrue(comm.rank() == 0 && comm.size() > 1));
    std::string text = comm.isRoot() ? "hello from rank 0" : "";
    comm.broadcast(text);
    CHECK(text == "hello from rank 0");
    CHECK(comm.min(comm.rank() + 3) == 3);
    const std::vector<double> mine{static_cast<double>(comm.rank()),
                                   -static_cast<double>(comm.rank()), 2.5};
    CHECK(comm.minEach(mine) == std::vector<double>{0.0, -(comm.size() - 1.0), 2.5});
    CHECK(comm.maxEach(mine) == std::vector<double>{comm.size() - 1.0, 0.0, 2.5});
    const int last = comm.size() - 1;
    std::array<int, 3> triple{comm.rank(), 7 * comm.rank(), -comm.rank()};
    comm.broadcast(triple, last);
    CHECK(triple == std::array<int, 3>{last, 7 * last, -last});
    double value = 0.25 * comm.rank();
    comm.broadcast(value, last);
    CHECK(value == 0.25 * last);
    const std::vector<long long> all = comm.allGather(10 * comm.rank());
    REQUIRE(all.size() == static_cast<std::size_t>(comm.size()));
    CHECK(all.back() == 10 * (comm.size() - 1));
}

TEST_CASE("sumReproducible gives the exact sum's bits on any rank count and distribution",
          "[base][mpi]") {
    const Comm comm;
    const int numValues = 120;
    // Large terms that cancel exactly between them (+-1e16) next to small
    // ones: a plain double sum of the list loses the small ones.
    auto value = [](int c) {
        const int m = c / 2;
        if (c % 2 == 1) {
            return 1.0 / (m + 1);
        }
        return m % 3 == 0 ? 1e16 : (m % 3 == 1 ? -1e16 : 0.0);
    };
    ExactSum reference;
    double plain = 0.0;
    for (int c = numValues - 1; c >= 0; --c) {
        reference.add(value(c));
        plain += value(c);
    }
    const double exact = reference.toDouble();
    double harmonic = 0.0;
    for (int m = numValues / 2 - 1; m >= 0; --m) {
        harmonic += 1.0 / (m + 1); // small terms first: accurate to an ulp or two
    }
    CHECK(exact == Approx(harmonic).epsilon(1e-15));
    CHECK(std::abs(plain - harmonic) > 0.1); // what the exact sum is for
    // Round robin, blocks, and everything on the last rank.
    for (int layout = 0; layout < 3; ++layout) {
        std::vector<double> mine;
        for (int c = 0; c < numValues; ++c) {
            const int owner = layout == 0   ? c % comm.size()
                              : layout == 1 ? c * comm.size() / numValues
                                            : comm.size() - 1;
            if (owner == comm.rank()) {
                mine.push_back(value(c));
            }
        }
        CHECK(comm.sumReproducible(mine) == exact);
    }
}

TEST_CASE("ExactSum is exact and independent of the order of additions", "[base]") {
    // Catastrophic cancellation: plain doubles give 0 for all three.
    ExactSum a;
    a.add(1e300);
    a.add(1.0);
    a.add(-1e300);
    CHECK(a.toDouble() == 1.0);
    ExactSum b;
    b.add(0x1p-1074); // the smallest subnormal
    b.add(1.0);
    b.add(-1.0);
    CHECK(b.toDouble() == 0x1p-1074);
    ExactSum c;
    c.add(-3.5);
    c.add(1e-20);
    c.add(-1e-20);
    CHECK(c.toDouble() == -3.5);
    // A random-looking set, added forwards, backwards and interleaved.
    std::vector<double> v;
    double x = 0.5;
    for (int i = 0; i < 1000; ++i) {
        x = 4.0 * x * (1.0 - x); // logistic map
        v.push_back((x - 0.5) * std::ldexp(1.0, (i * 37) % 200 - 100));
    }
    ExactSum forwards, backwards, split;
    for (double y : v) {
        forwards.add(y);
    }
    for (auto it = v.rbegin(); it != v.rend(); ++it) {
        backwards.add(*it);
    }
    ExactSum even, odd;
    for (std::size_t i = 0; i < v.size(); ++i) {
        (i % 2 == 0 ? even : odd).add(v[i]);
    }
    even.normalise();
    odd.normalise();
    for (std::size_t l = 0; l < split.limbs().size(); ++l) {
        split.limbs()[l] = even.limbs()[l] + odd.limbs()[l]; // what the allreduce does
    }
    CHECK(forwards.toDouble() == backwards.toDouble());
    CHECK(forwards.toDouble() == split.toDouble());
    // Infinity or NaN anywhere: NaN.
    ExactSum bad;
    bad.add(1.0);
    bad.add(std::numeric_limits<double>::infinity());
    CHECK(std::isnan(bad.toDouble()));
    // The largest doubles: no overflow of the accumulator.
    ExactSum big;
    for (int i = 0; i < 4; ++i) {
        big.add(std::numeric_limits<double>::max());
    }
    for (int i = 0; i < 4; ++i) {
        big.add(-std::numeric_limits<double>::max());
    }
    big.add(2.0);
    CHECK(big.toDouble() == 2.0);
}
