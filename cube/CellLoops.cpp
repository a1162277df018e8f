#include "cube/CellLoops.hpp"

#include "core/base/Error.hpp"

#include <string>

namespace cubefsi {

namespace {

// The interiors line up: same dimension, cells per side and cubes.
void checkSameInterior(const Field& y, const Field& x, const char* what) {
    const CubeLayout& a = y.layout();
    const CubeLayout& b = x.layout();
    if (a.dim != b.dim || a.n != b.n || y.numCubes() != x.numCubes()) {
        throw InternalError(std::string(what) + ": fields '" + y.name() + "' and '" + x.name() +
                            "' differ in size");
    }
}

} // namespace

void axpy(Field& y, Real a, const Field& x) {
    checkSameInterior(y, x, "axpy");
    const CubeLayout& L = y.layout();
    for (int lc = 0; lc < y.numCubes(); ++lc) {
        axpy(L, y.view(lc), a, x.view(lc));
    }
}

void scaleAdd(Field& y, Real a, const Field& x) {
    checkSameInterior(y, x, "scaleAdd");
    const CubeLayout& L = y.layout();
    for (int lc = 0; lc < y.numCubes(); ++lc) {
        scaleAdd(L, y.view(lc), a, x.view(lc));
    }
}

void subtract(Field& y, Real c) {
    const CubeLayout& L = y.layout();
    for (int lc = 0; lc < y.numCubes(); ++lc) {
        subtract(L, y.view(lc), c);
    }
}

std::vector<double> perCubeDots(const Field& a, const Field& b) {
    checkSameInterior(a, b, "perCubeDots");
    return perCubeSums(a.layout(), a.numCubes(), [&](int lc) {
        const ConstFieldView av = a.view(lc);
        const ConstFieldView bv = b.view(lc);
        return [av, bv](int i, int j, int k) { return av(i, j, k) * bv(i, j, k); };
    });
}

double dot(const Comm& comm, const Field& a, const Field& b) {
    return comm.sumReproducible(perCubeDots(a, b));
}

} // namespace cubefsi
