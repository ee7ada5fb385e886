// SPDX-License-Identifier: MIT
// An allocator whose value-less construct() default-initialises: resizing a std::vector of numbers then leaves the
// new elements unwritten (no zero fill), for buffers that are always written before they are read.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace spmhd {

/// std::allocator<T>, except that construct(p) with no arguments default-initialises (`new (p) T`), so that
/// std::vector<T, DefaultInitAllocator<T>>::resize(n) does not zero the new elements of a trivial T.
template <class T>
struct DefaultInitAllocator : std::allocator<T> {
    using value_type = T;
    template <class U>
    struct rebind { using other = DefaultInitAllocator<U>; };
    DefaultInitAllocator() noexcept = default;
    template <class U>
    DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

    template <class U>
    void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) { ::new (static_cast<void*>(p)) U; }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        std::allocator_traits<std::allocator<T>>::construct(static_cast<std::allocator<T>&>(*this), p,
                                                            std::forward<Args>(args)...);
    }
};

/// A vector whose resize() leaves new elements uninitialised (trivial T).
template <class T>
using uninitialised_vector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace spmhd
