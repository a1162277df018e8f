// CubeLayout, FieldView and Field: per-cube cell arrays with ghost cells.
//
// A cube block holds (N+2g)^d values, i fastest, then j, then k (no z ghosts
// in 2D). A Field stores ncomp blocks per owned cube (cube-major, SoA by
// component) in one contiguous array, in the Partition's local cube order.
// Kernels take a FieldView: a pointer to interior cell (0,0,0) and strides, so
// v(i, j, k) = origin[i + sy*j + sz*k] with i, j, k in [-g, N+g); sz is 0 in
// 2D, so k is ignored there. Nothing here communicates.
#pragma once

#include "core/base/Types.hpp"

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

namespace cubefsi {

struct CubeLayout {
    int dim = 3;   // 2 or 3
    int n = 16;    // interior cells per side
    int ghost = 2; // ghost layers on every side (none in z for 2D)

    int extent() const { return n + 2 * ghost; }
    int sy() const { return extent(); }
    int sz() const { return dim == 3 ? extent() * extent() : 0; }
    std::size_t blockSize() const {
        const auto e = static_cast<std::size_t>(extent());
        return dim == 3 ? e * e * e : e * e;
    }
    // Offset of interior cell (0,0,0) inside a block.
    std::size_t originOffset() const {
        return static_cast<std::size_t>(ghost) * (1 + static_cast<std::size_t>(sy())) +
               static_cast<std::size_t>(dim == 3 ? ghost : 0) * static_cast<std::size_t>(sz());
    }
    // Number of interior layers in z (1 in 2D).
    int nz() const { return dim == 3 ? n : 1; }
    // Ghost layers in z (0 in 2D).
    int gz() const { return dim == 3 ? ghost : 0; }
    bool operator==(const CubeLayout& o) const {
        return dim == o.dim && n == o.n && ghost == o.ghost;
    }
};

template <class T> struct BasicFieldView {
    T* origin = nullptr;
    int sy = 0;
    int sz = 0;

    BasicFieldView() = default;
    BasicFieldView(T* o, int strideY, int strideZ) : origin(o), sy(strideY), sz(strideZ) {}
    // A writable view converts to a read-only one.
    template <class U, class = std::enable_if_t<std::is_same_v<T, const U>>>
    BasicFieldView(const BasicFieldView<U>& v) : origin(v.origin), sy(v.sy), sz(v.sz) {}
    T& operator()(int i, int j, int k = 0) const { return origin[i + sy * j + sz * k]; }
};
using FieldView = BasicFieldView<Real>;
using ConstFieldView = BasicFieldView<const Real>;

// Unit offset along axis a (0, 1, 2), as the (di, dj, dk) of a view index.
struct Axis {
    int di, dj, dk;
    constexpr explicit Axis(int a) : di(a == 0), dj(a == 1), dk(a == 2) {}
};

class Field {
public:
    Field(std::string name, const CubeLayout& layout, int numCubes, int numComponents = 1);

    const std::string& name() const { return m_name; }
    const CubeLayout& layout() const { return m_layout; }
    int numCubes() const { return m_numCubes; }
    int numComponents() const { return m_numComponents; }

    Real* block(int localCube, int comp = 0) {
        return m_data.data() + blockIndex(localCube, comp) * m_layout.blockSize();
    }
    const Real* block(int localCube, int comp = 0) const {
        return m_data.data() + blockIndex(localCube, comp) * m_layout.blockSize();
    }
    FieldView view(int localCube, int comp = 0) {
        return FieldView{block(localCube, comp) + m_layout.originOffset(), m_layout.sy(),
                         m_layout.sz()};
    }
    ConstFieldView view(int localCube, int comp = 0) const {
        return ConstFieldView{block(localCube, comp) + m_layout.originOffset(), m_layout.sy(),
                              m_layout.sz()};
    }
    // A read-only view of a field the caller may write elsewhere (no cast to const).
    ConstFieldView cview(int localCube, int comp = 0) const { return view(localCube, comp); }

    void fill(Real value);
    std::vector<Real>& data() { return m_data; }
    const std::vector<Real>& data() const { return m_data; }

private:
    std::size_t blockIndex(int localCube, int comp) const {
        return static_cast<std::size_t>(localCube) * static_cast<std::size_t>(m_numComponents) +
               static_cast<std::size_t>(comp);
    }

    std::string m_name;
    CubeLayout m_layout;
    int m_numCubes;
    int m_numComponents;
    std::vector<Real> m_data;
};

} // namespace cubefsi
