#include "core/base/Comm.hpp"

#include <catch2/catch.hpp>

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
    const std::vector<long long> all = comm.allGather(10 * comm.rank());
    REQUIRE(all.size() == static_cast<std::size_t>(comm.size()));
    CHECK(all.back() == 10 * (comm.size() - 1));
}

TEST_CASE("sumOrdered gives the same bits on any rank count", "[base][mpi]") {
    const Comm comm;
    const int numCubes = 12;
    // Values whose sum depends on the order of addition in floating point.
    auto value = [](int c) { return 1.0 / (c + 1) + (c % 3 == 0 ? 1e16 : 0.0) - (c % 3 == 1 ? 1e16 : 0.0); };
    double serial = 0.0;
    for (int c = 0; c < numCubes; ++c) {
        serial += value(c);
    }
    std::vector<int> mine;
    std::vector<double> partial;
    for (int c = comm.rank(); c < numCubes; c += comm.size()) {
        mine.push_back(c);
        partial.push_back(value(c));
    }
    CHECK(comm.sumOrdered(partial, mine, numCubes) == serial);
}
