// SPDX-License-Identifier: MIT
// A thin RAII layer over the HDF5 C API for snapshots and checkpoints: files, groups, attributes, and 2D datasets
// written chunked with the Fletcher-32 checksum.  Every failure throws spmhd::io::h5::Error naming the file and item.
// Needs the HDF5 C library: link the CMake target spmhd::hdf5 (it defines SPMHD_HAS_HDF5).
#pragma once

#ifndef SPMHD_HAS_HDF5
#error "spmhd/io/hdf5.hpp needs HDF5: link the CMake target spmhd::hdf5 (on when libhdf5-dev is found)"
#endif

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace spmhd::io::h5 {

/// A file that cannot be written or read as expected (missing, truncated, corrupt, or of the wrong layout).
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// While alive, HDF5 prints no error stack of its own (the caller throws a message instead).
class QuietErrors {
public:
    QuietErrors() noexcept {
        H5Eget_auto2(H5E_DEFAULT, &fn_, &data_);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }
    ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, fn_, data_); }
    QuietErrors(const QuietErrors&) = delete;
    QuietErrors& operator=(const QuietErrors&) = delete;

private:
    H5E_auto2_t fn_ = nullptr;
    void* data_ = nullptr;
};

/// An owned hid_t with its close function.
class Handle {
public:
    using Closer = herr_t (*)(hid_t);
    Handle() = default;
    Handle(hid_t id, Closer close, const std::string& what) : id_(id), close_(close) {
        if (id < 0) throw Error("spmhd::io::h5: " + what);
    }
    Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) { reset(); id_ = std::exchange(o.id_, -1); close_ = o.close_; }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }
    hid_t id() const noexcept { return id_; }

private:
    void reset() noexcept {
        if (id_ >= 0 && close_) close_(id_);
        id_ = -1;
    }
    hid_t id_ = -1;
    Closer close_ = nullptr;
};

inline void check(herr_t status, const std::string& what) {
    if (status < 0) throw Error("spmhd::io::h5: " + what);
}

/// File (native) and memory types of the element types used.
template <class T> hid_t file_type();
template <class T> hid_t mem_type();
template <> inline hid_t file_type<double>() { return H5T_IEEE_F64LE; }
template <> inline hid_t mem_type<double>() { return H5T_NATIVE_DOUBLE; }
template <> inline hid_t file_type<std::int64_t>() { return H5T_STD_I64LE; }
template <> inline hid_t mem_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <> inline hid_t file_type<std::uint64_t>() { return H5T_STD_U64LE; }
template <> inline hid_t mem_type<std::uint64_t>() { return H5T_NATIVE_UINT64; }
template <> inline hid_t file_type<std::uint8_t>() { return H5T_STD_U8LE; }
template <> inline hid_t mem_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

/// Creates (truncates) a file in the HDF5 1.8+ format, whose superblock and object headers (with their attribute
/// messages) carry checksums: a corrupted metadata byte is then an error on opening or reading, not a misparse
/// (the 1.6 format that H5P_DEFAULT writes has none).  Readable by HDF5 >= 1.8, h5py, yt and ParaView.
inline Handle create_file(const std::string& path) {
    Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties"};
    check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V18, H5F_LIBVER_LATEST), "HDF5 format version bounds");
    return {H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()), H5Fclose, "cannot create '" + path + "'"};
}

/// Opens read-only; a missing, truncated (HDF5 checks the end-of-file address) or non-HDF5 file is an Error.
inline Handle open_file(const std::string& path) {
    QuietErrors quiet;
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw Error("spmhd::io: '" + path + "' is missing, unreadable or not an HDF5 file");
    return {H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
            "cannot open '" + path + "' (truncated or corrupt HDF5 file)"};
}

inline bool exists(hid_t loc, const std::string& name) {
    QuietErrors quiet;
    return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

inline Handle create_group(hid_t loc, const std::string& name) {
    return {H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
            "cannot create group '" + name + "'"};
}

inline Handle open_group(hid_t loc, const std::string& name, const std::string& file) {
    if (!exists(loc, name)) throw Error("spmhd::io: '" + file + "' has no group '" + name + "'");
    QuietErrors quiet;
    return {H5Gopen2(loc, name.c_str(), H5P_DEFAULT), H5Gclose, "cannot open group '" + name + "' in '" + file + "'"};
}

// --- attributes ---------------------------------------------------------------------------------------------

/// A 1D attribute of n elements (SWIFT writes even single numbers as arrays of one).
template <class T>
void write_attribute(hid_t loc, const std::string& name, const std::vector<T>& values) {
    const hsize_t n = values.size();
    Handle space{H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace for attribute '" + name + "'"};
    Handle attr{H5Acreate2(loc, name.c_str(), file_type<T>(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "cannot create attribute '" + name + "'"};
    check(H5Awrite(attr.id(), mem_type<T>(), values.data()), "cannot write attribute '" + name + "'");
}
template <class T>
void write_attribute(hid_t loc, const std::string& name, T value) {
    write_attribute(loc, name, std::vector<T>{value});
}

/// A fixed-length ASCII string attribute (h5py reads it as bytes, as yt's SWIFT frontend expects for Header/Code).
inline void write_attribute(hid_t loc, const std::string& name, const std::string& value) {
    Handle type{H5Tcopy(H5T_C_S1), H5Tclose, "string type"};
    check(H5Tset_size(type.id(), std::max<std::size_t>(1, value.size())), "string size");
    check(H5Tset_strpad(type.id(), H5T_STR_NULLPAD), "string padding");
    Handle space{H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace"};
    Handle attr{H5Acreate2(loc, name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                "cannot create attribute '" + name + "'"};
    const std::string padded = value.empty() ? std::string(1, '\0') : value;
    check(H5Awrite(attr.id(), type.id(), padded.data()), "cannot write attribute '" + name + "'");
}
inline void write_attribute(hid_t loc, const std::string& name, const char* value) {
    write_attribute(loc, name, std::string(value));
}

inline bool has_attribute(hid_t loc, const std::string& name) {
    QuietErrors quiet;
    return H5Aexists(loc, name.c_str()) > 0;
}

/// Reads a numeric attribute of any size, converted to T; `where` names the group for the message.
template <class T>
std::vector<T> read_attribute(hid_t loc, const std::string& name, const std::string& where) {
    if (!has_attribute(loc, name)) throw Error("spmhd::io: " + where + " has no attribute '" + name + "'");
    QuietErrors quiet;
    Handle attr{H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute '" + name + "' of " + where};
    Handle space{H5Aget_space(attr.id()), H5Sclose, "attribute dataspace"};
    const hssize_t n = H5Sget_simple_extent_npoints(space.id());
    Handle type{H5Aget_type(attr.id()), H5Tclose, "attribute type"};
    const H5T_class_t cls = H5Tget_class(type.id());
    if (n < 1 || (cls != H5T_INTEGER && cls != H5T_FLOAT))
        throw Error("spmhd::io: attribute '" + name + "' of " + where + " is not a number");
    std::vector<T> v(static_cast<std::size_t>(n));
    check(H5Aread(attr.id(), mem_type<T>(), v.data()), "cannot read attribute '" + name + "' of " + where);
    return v;
}
template <class T>
T read_scalar_attribute(hid_t loc, const std::string& name, const std::string& where) {
    const auto v = read_attribute<T>(loc, name, where);
    if (v.size() != 1) throw Error("spmhd::io: attribute '" + name + "' of " + where + " should hold one value");
    return v[0];
}

/// Reads a string attribute (fixed or variable length).
inline std::string read_string_attribute(hid_t loc, const std::string& name, const std::string& where) {
    if (!has_attribute(loc, name)) throw Error("spmhd::io: " + where + " has no attribute '" + name + "'");
    QuietErrors quiet;
    Handle attr{H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open attribute '" + name + "' of " + where};
    Handle type{H5Aget_type(attr.id()), H5Tclose, "attribute type"};
    if (H5Tget_class(type.id()) != H5T_STRING)
        throw Error("spmhd::io: attribute '" + name + "' of " + where + " is not a string");
    if (H5Tis_variable_str(type.id()) > 0) {
        char* s = nullptr;
        Handle mt{H5Tcopy(H5T_C_S1), H5Tclose, "string type"};
        check(H5Tset_size(mt.id(), H5T_VARIABLE), "string type");
        check(H5Aread(attr.id(), mt.id(), &s), "cannot read attribute '" + name + "' of " + where);
        std::string out = s ? s : "";
        H5free_memory(s);
        return out;
    }
    const std::size_t size = H5Tget_size(type.id());
    std::string out(size, '\0');
    check(H5Aread(attr.id(), type.id(), out.data()), "cannot read attribute '" + name + "' of " + where);
    out.resize(std::min(out.size(), out.find('\0')));
    return out;
}

/// Names of all attributes of an object, in name order.
inline std::vector<std::string> attribute_names(hid_t loc) {
    std::vector<std::string> names;
    hsize_t idx = 0;
    auto collect = [](hid_t, const char* name, const H5A_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
    };
    check(H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names), "cannot list attributes");
    return names;
}

// --- datasets -------------------------------------------------------------------------------------------------

/// Writes a rows x cols dataset (row-major `data`, cols == 1 gives a 1D dataset), chunked and Fletcher-32
/// checksummed so that a corrupted block is detected on reading.  Returns the dataset for its attributes.
template <class T>
Handle write_dataset(hid_t loc, const std::string& name, const T* data, std::size_t rows, std::size_t cols) {
    const hsize_t dims[2] = {rows, cols};
    const int rank = cols == 1 ? 1 : 2;
    Handle space{H5Screate_simple(rank, dims, nullptr), H5Sclose, "dataspace for '" + name + "'"};
    Handle plist{H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties"};
    if (rows > 0) {  // a chunk of about 64 KiB
        const hsize_t chunk[2] = {std::clamp<hsize_t>(hsize_t(65536 / (sizeof(T) * cols)), 1, rows), cols};
        check(H5Pset_chunk(plist.id(), rank, chunk), "chunking of '" + name + "'");
        check(H5Pset_fletcher32(plist.id()), "Fletcher-32 filter on '" + name + "'");
    }
    Handle set{H5Dcreate2(loc, name.c_str(), file_type<T>(), space.id(), H5P_DEFAULT, plist.id(), H5P_DEFAULT),
               H5Dclose, "cannot create dataset '" + name + "'"};
    if (rows > 0) check(H5Dwrite(set.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "cannot write '" + name + "'");
    return set;
}

/// A dataset read back: its shape and row-major values.
template <class T>
struct Array2 {
    std::size_t rows = 0, cols = 0;
    std::vector<T> values;
    T operator()(std::size_t i, std::size_t j) const { return values[i * cols + j]; }
};

/// Reads dataset `name` of `group`; a failed checksum, a short read or a wrong rank is an Error naming it.
template <class T>
Array2<T> read_dataset(hid_t group, const std::string& name, const std::string& where) {
    if (!exists(group, name)) throw Error("spmhd::io: " + where + " has no dataset '" + name + "'");
    QuietErrors quiet;
    Handle set{H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open dataset '" + name + "' in " + where};
    Handle space{H5Dget_space(set.id()), H5Sclose, "dataspace of '" + name + "'"};
    const int rank = H5Sget_simple_extent_ndims(space.id());
    if (rank != 1 && rank != 2) throw Error("spmhd::io: dataset '" + name + "' in " + where + " is not 1D or 2D");
    hsize_t dims[2] = {0, 1};
    H5Sget_simple_extent_dims(space.id(), dims, nullptr);
    Array2<T> out;
    out.rows = dims[0];
    out.cols = rank == 2 ? dims[1] : 1;
    out.values.resize(out.rows * out.cols);
    if (!out.values.empty() &&
        H5Dread(set.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) < 0)
        throw Error("spmhd::io: cannot read dataset '" + name + "' in " + where +
                    " (checksum mismatch or truncated data: the file is corrupt)");
    return out;
}

/// Names of the links (groups, datasets) in a group, in name order.
inline std::vector<std::string> member_names(hid_t group) {
    H5G_info_t info;
    check(H5Gget_info(group, &info), "group info");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (len < 0) throw Error("spmhd::io::h5: cannot read a member name");
        std::string s(static_cast<std::size_t>(len) + 1, '\0');
        H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT);
        s.resize(static_cast<std::size_t>(len));
        names.push_back(std::move(s));
    }
    return names;
}

}  // namespace spmhd::io::h5
