// SPDX-License-Identifier: MIT
// type_name<T>(): the compiler's spelling of a type (g++ and clang), recorded in snapshots as the composed policies.
#pragma once

#include <string>
#include <string_view>

namespace spmhd::io {

/// "spmhd::Physics<false, 1, spmhd::kernel::CubicSpline, ...>" from __PRETTY_FUNCTION__, whose form is
/// "... type_name() [with T = X; ...]" (g++) or "... type_name() [T = X]" (clang).
template <class T>
std::string type_name() {
    const std::string_view f = __PRETTY_FUNCTION__;
    const auto start = f.find("T = ");
    if (start == std::string_view::npos) return std::string(f);
    const auto from = start + 4;
    auto end = f.find(';', from);
    if (end == std::string_view::npos) end = f.rfind(']');
    return std::string(f.substr(from, end - from));
}

}  // namespace spmhd::io
