// Small RAII and typed helpers over the HDF5 C API shared by the checkpoint
// and snapshot writers (io/ only). Row selections: a [rows, width] data set
// (width 1: 1D) written or read as blocks of whole rows in increasing order,
// so a rank's contiguous buffer maps onto its blocks in file order.
#pragma once

#include "core/base/Error.hpp"

#include <hdf5.h>

#include <algorithm>
#include <string>
#include <vector>

namespace cubefsi::hdf5 {

// RAII for one HDF5 identifier.
class H5Id {
public:
    H5Id(hid_t id, herr_t (*close)(hid_t)) : m_id(id), m_close(close) {}
    H5Id(const H5Id&) = delete;
    H5Id& operator=(const H5Id&) = delete;
    ~H5Id() {
        if (m_id >= 0) {
            m_close(m_id);
        }
    }
    hid_t get() const { return m_id; }
    bool valid() const { return m_id >= 0; }
    // Closes now: a file closes only once its groups and data sets are.
    void close() {
        if (m_id >= 0) {
            m_close(m_id);
        }
        m_id = -1;
    }

private:
    hid_t m_id;
    herr_t (*m_close)(hid_t);
};

inline void silenceHdf5() {
    static bool done = false;
    if (!done) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // errors become IoError messages instead
        done = true;
    }
}

template <class T> hid_t nativeType();
template <> inline hid_t nativeType<int>() {
    return H5T_NATIVE_INT;
}
template <> inline hid_t nativeType<long long>() {
    return H5T_NATIVE_LLONG;
}
template <> inline hid_t nativeType<double>() {
    return H5T_NATIVE_DOUBLE;
}

template <class T>
void writeAttribute(hid_t where, const char* name, const T* values, hsize_t count) {
    H5Id space(H5Screate_simple(1, &count, nullptr), H5Sclose);
    H5Id attr(H5Acreate2(where, name, nativeType<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
              H5Aclose);
    if (!attr.valid() || H5Awrite(attr.get(), nativeType<T>(), values) < 0) {
        throw IoError(std::string("checkpoint: cannot write attribute ") + name);
    }
}

template <class T> void writeAttribute(hid_t where, const char* name, T value) {
    writeAttribute(where, name, &value, 1);
}

inline void writeStringAttribute(hid_t where, const char* name, const std::string& value) {
    H5Id type(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(type.get(), std::max<std::size_t>(1, value.size()));
    H5Tset_strpad(type.get(), H5T_STR_NULLTERM);
    H5Id space(H5Screate(H5S_SCALAR), H5Sclose);
    H5Id attr(H5Acreate2(where, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    std::string padded = value.empty() ? std::string(1, '\0') : value;
    if (!attr.valid() || H5Awrite(attr.get(), type.get(), padded.data()) < 0) {
        throw IoError(std::string("checkpoint: cannot write attribute ") + name);
    }
}

// Readers return false when the attribute is missing or of the wrong shape.
template <class T> bool readAttribute(hid_t where, const char* name, T* values, hsize_t count) {
    if (H5Aexists(where, name) <= 0) {
        return false;
    }
    H5Id attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    H5Id space(H5Aget_space(attr.get()), H5Sclose);
    if (H5Sget_simple_extent_npoints(space.get()) != static_cast<hssize_t>(count)) {
        return false;
    }
    return H5Aread(attr.get(), nativeType<T>(), values) >= 0;
}

inline bool readStringAttribute(hid_t where, const char* name, std::string& out) {
    if (H5Aexists(where, name) <= 0) {
        return false;
    }
    H5Id attr(H5Aopen(where, name, H5P_DEFAULT), H5Aclose);
    H5Id type(H5Aget_type(attr.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_STRING) {
        return false;
    }
    // One byte more than stored: a null-padded string that fills its size
    // (as h5py writes them) keeps its last character.
    const std::size_t size = H5Tget_size(type.get()) + 1;
    std::string buffer(size, '\0');
    H5Id memType(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memType.get(), size);
    if (H5Aread(attr.get(), memType.get(), buffer.data()) < 0) {
        return false;
    }
    out = buffer.substr(0, buffer.find('\0'));
    return true;
}

// A selection of whole rows [first, first + count) of a [rows, width] data
// set, one block per entry (in increasing row order).
struct RowBlocks {
    std::vector<hsize_t> first, count;
    hsize_t rows() const {
        hsize_t n = 0;
        for (const hsize_t c : count) {
            n += c;
        }
        return n;
    }
};

inline void selectRows(hid_t fileSpace, const RowBlocks& blocks, hsize_t width) {
    H5Sselect_none(fileSpace);
    for (std::size_t b = 0; b < blocks.first.size(); ++b) {
        if (blocks.count[b] == 0) {
            continue;
        }
        const hsize_t start[2] = {blocks.first[b], 0};
        const hsize_t count[2] = {blocks.count[b], width};
        H5Sselect_hyperslab(fileSpace, H5S_SELECT_OR, start, nullptr, count,
                            nullptr); // 1D: first entries only
    }
}

// Reads rows of a data set independently; false on any failure (the caller
// reduces the verdict over the ranks).
template <class T>
bool readRows(hid_t group, const char* name, hsize_t expectRows, hsize_t width,
              const RowBlocks& blocks, std::vector<T>& local) {
    if (H5Lexists(group, name, H5P_DEFAULT) <= 0) {
        return false;
    }
    H5Id set(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
    H5Id fileSpace(H5Dget_space(set.get()), H5Sclose);
    const int rankOfSpace = H5Sget_simple_extent_ndims(fileSpace.get());
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(fileSpace.get(), dims, nullptr);
    if (rankOfSpace != (width == 1 ? 1 : 2) || dims[0] != expectRows ||
        (rankOfSpace == 2 && dims[1] != width)) {
        return false;
    }
    const hsize_t mine = blocks.rows() * width;
    local.assign(static_cast<std::size_t>(mine), T{});
    if (expectRows == 0) {
        return true; // an empty data set has nothing to read
    }
    H5Id memSpace(H5Screate_simple(1, &mine, nullptr), H5Sclose);
    selectRows(fileSpace.get(), blocks, width);
    if (mine == 0) {
        H5Sselect_none(memSpace.get());
    }
    return H5Dread(set.get(), nativeType<T>(), memSpace.get(), fileSpace.get(), H5P_DEFAULT,
                   local.data()) >= 0;
}

} // namespace cubefsi::hdf5
