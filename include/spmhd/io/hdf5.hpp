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
#include <cstdio>
#include <cstring>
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

/// Attributes and links kept in the object header (compact storage) up to this many per object; beyond it HDF5
/// moves them to a fractal heap indexed by a B-tree (dense storage).  Compact storage makes small files small
/// (no heap blocks per dataset) and leaves the reader fewer structures to parse.
inline constexpr unsigned compact_limit = 256;

/// Creates (truncates) a file in the HDF5 1.10 format: the superblock (version 3), every object header (with its
/// attribute and link messages) and every chunk index (single chunk or fixed array) carry a checksum, so a
/// corrupted metadata byte is an error on opening or reading, not a misparse; the data chunks carry Fletcher-32.
/// (The 1.6 format that H5P_DEFAULT writes has no metadata checksums; the 1.8 format still indexes chunks with
/// version-1 B-trees, which have none.)  Readable by HDF5 >= 1.10 (h5py, yt, ParaView).
inline Handle create_file(const std::string& path) {
    Handle fapl{H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties"};
    check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_V110, H5F_LIBVER_LATEST), "HDF5 format version bounds");
    Handle fcpl{H5Pcreate(H5P_FILE_CREATE), H5Pclose, "file creation properties"};
    check(H5Pset_link_phase_change(fcpl.id(), compact_limit, compact_limit - 1), "root group link storage");
    return {H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()), H5Fclose, "cannot create '" + path + "'"};
}

/// The first bytes of a file, checked before HDF5 parses any of it: the signature at offset 0 (spmhd writes no
/// user block), a superblock of version 2 or 3 (the 1.8+ formats, whose superblock and object headers carry
/// checksums; versions 0 and 1 have none) with 8-byte offsets and lengths, and an end-of-file address within the
/// file.  libhdf5 1.10.8 reads unchecksummed metadata without bounds checks in places and can crash on a corrupt
/// one (tests/fuzz/README.md); behind this gate every metadata block of the file is checksummed, so corruption is
/// refused by HDF5 before it is parsed.  A file built to pass the checksums on purpose is not guarded against.
inline void check_format(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) throw Error("spmhd::io: '" + path + "' is missing or unreadable");
    unsigned char sb[48] = {};
    const std::size_t got = std::fread(sb, 1, sizeof sb, f);
    std::uint64_t file_size = 0;
    if (std::fseek(f, 0, SEEK_END) == 0) {
        const long end = std::ftell(f);
        file_size = end > 0 ? std::uint64_t(end) : 0;
    }
    std::fclose(f);
    static constexpr unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    if (got < 9 || std::memcmp(sb, signature, 8) != 0)
        throw Error("spmhd::io: '" + path + "' is not an HDF5 file written by spmhd (no HDF5 signature at offset 0)");
    const unsigned version = sb[8];
    if (version < 2)
        throw Error("spmhd::io: '" + path + "' is in the HDF5 1.6 file format (superblock version " +
                    std::to_string(version) + "), whose metadata carry no checksums: spmhd reads only the checksummed "
                    "1.8+ formats (HDF5 can crash on corrupt unchecksummed metadata); convert it with h5repack -L");
    if (version > 3)
        throw Error("spmhd::io: '" + path + "' has superblock version " + std::to_string(version) +
                    ", newer than this reader knows (2 or 3)");
    if (got < sizeof sb || sb[9] != 8 || sb[10] != 8)
        throw Error("spmhd::io: '" + path + "' is truncated or corrupt (HDF5 superblock with offsets of " +
                    std::to_string(sb[9]) + " and lengths of " + std::to_string(sb[10]) + " bytes; spmhd writes 8)");
    // base address, superblock extension address, end-of-file address, root object header address, checksum
    std::uint64_t eof = 0;
    for (int b = 7; b >= 0; --b) eof = (eof << 8) | sb[28 + b];
    if (eof > file_size)
        throw Error("spmhd::io: '" + path + "' is truncated or corrupt: its superblock records " + std::to_string(eof) +
                    " bytes, the file has " + std::to_string(file_size));
}

/// Opens read-only after check_format; a missing, truncated, corrupt or non-HDF5 file is an Error.
inline Handle open_file(const std::string& path) {
    check_format(path);
    QuietErrors quiet;
    if (H5Fis_hdf5(path.c_str()) <= 0)
        throw Error("spmhd::io: '" + path + "' is missing, unreadable or not an HDF5 file");
    return {H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose,
            "cannot open '" + path + "' (truncated or corrupt HDF5 file)"};
}

/// Size in bytes of the file that holds `loc`.
inline std::uint64_t file_size(hid_t loc) {
    Handle file{H5Iget_file_id(loc), H5Fclose, "file of an object"};
    hsize_t size = 0;
    check(H5Fget_filesize(file.id(), &size), "file size");
    return size;
}

inline bool exists(hid_t loc, const std::string& name) {
    QuietErrors quiet;
    return H5Lexists(loc, name.c_str(), H5P_DEFAULT) > 0;
}

inline Handle create_group(hid_t loc, const std::string& name) {
    Handle gcpl{H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "group creation properties"};
    check(H5Pset_link_phase_change(gcpl.id(), compact_limit, compact_limit - 1), "link storage of '" + name + "'");
    check(H5Pset_attr_phase_change(gcpl.id(), compact_limit, compact_limit - 1), "attribute storage of '" + name + "'");
    return {H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT), H5Gclose,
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

/// A number type the readers accept: an integer of 1, 2, 4 or 8 bytes, or an IEEE float of 4 or 8 bytes (either
/// byte order).  Anything else (custom float layouts, long double, enums, compounds) is refused before HDF5 is
/// asked to convert it.
inline bool is_plain_number(hid_t type) {
    const H5T_class_t cls = H5Tget_class(type);
    const std::size_t size = H5Tget_size(type);
    if (cls == H5T_INTEGER) return size == 1 || size == 2 || size == 4 || size == 8;
    if (cls != H5T_FLOAT) return false;
    for (hid_t ieee : {H5T_IEEE_F32LE, H5T_IEEE_F64LE, H5T_IEEE_F32BE, H5T_IEEE_F64BE})
        if (H5Tequal(type, ieee) > 0) return true;
    return false;
}

/// Number of elements of a scalar or 1D dataspace, or -1 for any other (null, 2D and up).
inline hssize_t points_1d(hid_t space) {
    const H5S_class_t cls = H5Sget_simple_extent_type(space);
    if (cls == H5S_SCALAR) return 1;
    if (cls != H5S_SIMPLE || H5Sget_simple_extent_ndims(space) != 1) return -1;
    return H5Sget_simple_extent_npoints(space);
}

/// Reads a numeric attribute (scalar or 1D, 1 to max_size elements of a plain number type), converted to T;
/// `where` names the group for the message.
template <class T>
std::vector<T> read_attribute(hid_t loc, const std::string& name, const std::string& where, std::size_t max_size = 64) {
    if (!has_attribute(loc, name)) throw Error("spmhd::io: " + where + " has no attribute '" + name + "'");
    QuietErrors quiet;
    const std::string what = "attribute '" + name + "' of " + where;
    Handle attr{H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open " + what};
    Handle type{H5Aget_type(attr.id()), H5Tclose, "type of " + what};
    if (!is_plain_number(type.id())) throw Error("spmhd::io: " + what + " is not a number");
    Handle space{H5Aget_space(attr.id()), H5Sclose, "dataspace of " + what};
    const hssize_t n = points_1d(space.id());
    if (n < 1 || std::size_t(n) > max_size)
        throw Error("spmhd::io: " + what + " should hold 1 to " + std::to_string(max_size) + " numbers");
    std::vector<T> v(static_cast<std::size_t>(n));
    check(H5Aread(attr.id(), mem_type<T>(), v.data()), "cannot read " + what);
    return v;
}
template <class T>
T read_scalar_attribute(hid_t loc, const std::string& name, const std::string& where) {
    const auto v = read_attribute<T>(loc, name, where);
    if (v.size() != 1) throw Error("spmhd::io: attribute '" + name + "' of " + where + " should hold one value");
    return v[0];
}

/// Longest string attribute read (an object header message holds at most 64 KiB).
inline constexpr std::size_t max_string_size = 65536;

/// Reads a fixed-length string attribute (scalar or one element), as write_attribute writes it.  Variable-length
/// strings are refused: their characters live in a global heap, which carries no checksum.
inline std::string read_string_attribute(hid_t loc, const std::string& name, const std::string& where) {
    if (!has_attribute(loc, name)) throw Error("spmhd::io: " + where + " has no attribute '" + name + "'");
    QuietErrors quiet;
    const std::string what = "attribute '" + name + "' of " + where;
    Handle attr{H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose, "cannot open " + what};
    Handle type{H5Aget_type(attr.id()), H5Tclose, "type of " + what};
    if (H5Tget_class(type.id()) != H5T_STRING) throw Error("spmhd::io: " + what + " is not a string");
    if (H5Tis_variable_str(type.id()) != 0)
        throw Error("spmhd::io: " + what + " is a variable-length string (spmhd writes and reads fixed-length ones)");
    Handle space{H5Aget_space(attr.id()), H5Sclose, "dataspace of " + what};
    if (points_1d(space.id()) != 1) throw Error("spmhd::io: " + what + " should hold one string");
    const std::size_t size = H5Tget_size(type.id());
    if (size < 1 || size > max_string_size)
        throw Error("spmhd::io: " + what + " is a string of " + std::to_string(size) + " bytes (1 to " +
                    std::to_string(max_string_size) + " expected)");
    Handle mt{H5Tcopy(H5T_C_S1), H5Tclose, "string type"};
    check(H5Tset_size(mt.id(), size), "string type");
    check(H5Tset_strpad(mt.id(), H5T_STR_NULLPAD), "string padding");
    std::string out(size, '\0');
    check(H5Aread(attr.id(), mt.id(), out.data()), "cannot read " + what);
    out.resize(std::min(out.size(), out.find('\0')));
    return out;
}

/// Names of the attributes of an object whose attribute names are not known in advance (/Parameters,
/// /Checkpoint/Counters), in name order; at most max_count of them, each at most max_string_size bytes.
/// (Every HDF5 call that finds an attribute, by name or by index, walks the same attribute messages; the file's
/// metadata checksums, checked by check_format's gate and by HDF5, are what keeps a corrupt message from them.)
inline std::vector<std::string> attribute_names(hid_t loc, std::size_t max_count = 65536) {
    struct Out {
        std::vector<std::string> names;
        std::size_t max_count;
        bool too_many = false;
    } out{{}, max_count};
    auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        auto& o = *static_cast<Out*>(data);
        if (o.names.size() >= o.max_count) { o.too_many = true; return 1; }
        o.names.emplace_back(name, ::strnlen(name, max_string_size));
        return 0;
    };
    hsize_t idx = 0;
    {
        QuietErrors quiet;
        check(H5Aiterate2(loc, H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &out), "cannot list attributes");
    }
    if (out.too_many) throw Error("spmhd::io: more than " + std::to_string(max_count) + " attributes on one object");
    return std::move(out.names);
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
    check(H5Pset_attr_phase_change(plist.id(), compact_limit, compact_limit - 1), "attribute storage of '" + name + "'");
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

/// What a reader expects of a dataset: the number of rows (or any, for the first dataset that sets it) and at
/// most max_cols columns.
struct Expect {
    static constexpr std::size_t any_rows = std::size_t(-1);
    std::size_t rows = any_rows;
    std::size_t max_cols = 16;
};

/// Whether every element of a dataset is stored in the file: every chunk of a chunked one (HDF5 would fill a missing
/// chunk in with the fill value), all bytes of a contiguous one.
inline bool fully_stored(hid_t set, hid_t space, int rank, const hsize_t* dims, std::uint64_t bytes) {
    Handle dcpl{H5Dget_create_plist(set), H5Pclose, "dataset creation properties"};
    const H5D_layout_t layout = H5Pget_layout(dcpl.id());
    if (layout == H5D_COMPACT) return true;
    if (layout != H5D_CHUNKED) return H5Dget_storage_size(set) >= bytes;
    hsize_t chunk[2] = {0, 0};
    if (H5Pget_chunk(dcpl.id(), rank, chunk) != rank) return false;
    hsize_t expected = 1;
    for (int k = 0; k < rank; ++k) {
        if (chunk[k] == 0) return false;
        expected *= (dims[k] + chunk[k] - 1) / chunk[k];
    }
    hsize_t stored = 0;
    return H5Dget_num_chunks(set, space, &stored) >= 0 && stored == expected;
}

/// Reads dataset `name` of `group` as T.  Before anything is allocated or read it checks the element type (a plain
/// number, is_plain_number), the shape (1D, or 2D with 1 to expect.max_cols columns; expect.rows rows where given)
/// and that the file stores every element (no chunk missing, which HDF5 would fill in, nor more elements than the
/// file has bytes).  A failed Fletcher-32 checksum or a short read is an Error naming the dataset, as is each of
/// these checks.
template <class T>
Array2<T> read_dataset(hid_t group, const std::string& name, const std::string& where, Expect expect = {}) {
    if (!exists(group, name)) throw Error("spmhd::io: " + where + " has no dataset '" + name + "'");
    QuietErrors quiet;
    const std::string what = "dataset '" + name + "' in " + where;
    Handle set{H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open " + what};
    Handle type{H5Dget_type(set.id()), H5Tclose, "type of " + what};
    if (!is_plain_number(type.id())) throw Error("spmhd::io: " + what + " does not hold numbers");
    Handle space{H5Dget_space(set.id()), H5Sclose, "dataspace of " + what};
    const int rank = H5Sget_simple_extent_type(space.id()) == H5S_SIMPLE ? H5Sget_simple_extent_ndims(space.id()) : -1;
    if (rank != 1 && rank != 2) throw Error("spmhd::io: " + what + " is not 1D or 2D");
    hsize_t dims[2] = {0, 1};
    check(H5Sget_simple_extent_dims(space.id(), dims, nullptr), "shape of " + what);
    if (dims[1] < 1 || dims[1] > expect.max_cols)
        throw Error("spmhd::io: " + what + " has " + std::to_string(dims[1]) + " columns (1 to " +
                    std::to_string(expect.max_cols) + " expected)");
    if (expect.rows != Expect::any_rows && dims[0] != expect.rows)
        throw Error("spmhd::io: " + what + " has " + std::to_string(dims[0]) + " rows, " +
                    std::to_string(expect.rows) + " expected");
    const std::uint64_t elements = dims[0] * dims[1];  // dims[1] <= max_cols: no overflow before the check below
    const std::uint64_t bytes_in_file = file_size(set.id());
    if (dims[0] > bytes_in_file || elements > bytes_in_file / H5Tget_size(type.id()))
        throw Error("spmhd::io: " + what + " claims " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) +
                    " elements, more than the file of " + std::to_string(bytes_in_file) + " bytes can hold");
    if (elements > 0 && !fully_stored(set.id(), space.id(), rank, dims, elements * H5Tget_size(type.id())))
        throw Error("spmhd::io: " + what + " is not fully stored (missing data chunks: the file is corrupt)");
    Array2<T> out;
    out.rows = dims[0];
    out.cols = rank == 2 ? dims[1] : 1;
    out.values.resize(out.rows * out.cols);
    if (!out.values.empty() &&
        H5Dread(set.id(), mem_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, out.values.data()) < 0)
        throw Error("spmhd::io: cannot read " + what + " (checksum mismatch or truncated data: the file is corrupt)");
    return out;
}

/// Names of the links (groups, datasets) in a group, in name order; at most max_count.
inline std::vector<std::string> member_names(hid_t group, std::size_t max_count = 4096) {
    QuietErrors quiet;
    H5G_info_t info;
    check(H5Gget_info(group, &info), "group info");
    if (info.nlinks > max_count)
        throw Error("spmhd::io: a group has " + std::to_string(info.nlinks) + " members (at most " +
                    std::to_string(max_count) + " read)");
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (len < 0 || std::size_t(len) > max_string_size) throw Error("spmhd::io::h5: cannot read a member name");
        std::string s(static_cast<std::size_t>(len) + 1, '\0');
        if (H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size(), H5P_DEFAULT) != len)
            throw Error("spmhd::io::h5: cannot read a member name");
        s.resize(static_cast<std::size_t>(len));
        names.push_back(std::move(s));
    }
    return names;
}

}  // namespace spmhd::io::h5
