// SPDX-License-Identifier: MIT
// A small XDMF (v3) description beside a snapshot, so that ParaView (Xdmf3 reader) or VisIt opens the particles:
// a Polyvertex grid on /PartType0/Coordinates with one attribute per /PartType0 dataset, read from the HDF5 file.
#pragma once

#include "spmhd/io/hdf5.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace spmhd::io {

/// Writes `xdmf_path` describing the snapshot `h5_path` (referenced by its file name, so keep them side by side).
inline void write_xdmf(const std::string& xdmf_path, const std::string& h5_path) {
    auto file = h5::open_file(h5_path);
    auto header = h5::open_group(file.id(), "Header", h5_path);
    const auto n = h5::read_attribute<std::uint64_t>(header.id(), "NumPart_ThisFile", h5_path)[0];
    const double t = h5::read_scalar_attribute<double>(header.id(), "Time", h5_path);
    auto parts = h5::open_group(file.id(), "PartType0", h5_path);
    const std::string ref = std::filesystem::path(h5_path).filename().string() + ":/PartType0/";
    const std::string tmp = xdmf_path + ".tmp";
    {
        std::ofstream f(tmp);
        if (!f) throw h5::Error("spmhd::io: cannot write '" + tmp + "'");
        char time[32];
        std::snprintf(time, sizeof time, "%.17g", t);
        auto item = [&](const std::string& name, hsize_t cols, const char* type, int precision) {
            f << "        <DataItem Dimensions=\"" << n;
            if (cols > 1) f << ' ' << cols;
            f << "\" NumberType=\"" << type << "\" Precision=\"" << precision << "\" Format=\"HDF\">" << ref << name
              << "</DataItem>\n";
        };
        f << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n  <Domain>\n"
          << "    <Grid Name=\"PartType0\" GridType=\"Uniform\">\n      <Time Value=\"" << time << "\"/>\n"
          << "      <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\"/>\n"
          << "      <Geometry GeometryType=\"XYZ\">\n";
        item("Coordinates", 3, "Float", 8);
        f << "      </Geometry>\n";
        for (const auto& name : h5::member_names(parts.id())) {
            if (name == "Coordinates") continue;
            h5::QuietErrors quiet;
            h5::Handle set{H5Dopen2(parts.id(), name.c_str(), H5P_DEFAULT), H5Dclose, "cannot open " + name};
            h5::Handle space{H5Dget_space(set.id()), H5Sclose, "dataspace"};
            h5::Handle type{H5Dget_type(set.id()), H5Tclose, "type"};
            hsize_t dims[2] = {0, 1};
            const int rank = H5Sget_simple_extent_ndims(space.id());
            H5Sget_simple_extent_dims(space.id(), dims, nullptr);
            const hsize_t cols = rank == 2 ? dims[1] : 1;
            const bool is_float = H5Tget_class(type.id()) == H5T_FLOAT;
            const bool is_unsigned = H5Tget_sign(type.id()) == H5T_SGN_NONE;
            const int precision = int(H5Tget_size(type.id()));
            f << "      <Attribute Name=\"" << name << "\" AttributeType=\"" << (cols == 3 ? "Vector" : "Scalar")
              << "\" Center=\"Node\">\n";
            const char* number = is_float ? "Float" : precision == 1 ? (is_unsigned ? "UChar" : "Char")
                                                   : is_unsigned ? "UInt" : "Int";  // XDMF's NumberType names
            item(name, cols, number, precision);
            f << "      </Attribute>\n";
        }
        f << "    </Grid>\n  </Domain>\n</Xdmf>\n";
        if (!f.flush()) throw h5::Error("spmhd::io: writing '" + tmp + "' failed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, xdmf_path, ec);
    if (ec) throw h5::Error("spmhd::io: cannot rename '" + tmp + "' to '" + xdmf_path + "': " + ec.message());
}

}  // namespace spmhd::io
