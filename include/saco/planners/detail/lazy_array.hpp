#pragma once
// Internal: a fixed-size array of trivially copyable values whose memory is taken from the
// system only where it is written. A search's per-cell tables (g, parent, stamps) are read only
// at cells the search has stamped, so a query pays for the cells it touches, not for the map:
// zeroed arrays come from calloc (large ones are fresh zero pages, mapped on first touch),
// unspecified ones from malloc.

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

namespace saco::detail {

template <class T>
class LazyArray {
    static_assert(std::is_trivially_copyable_v<T>);

  public:
    /// n elements, all zero bits.
    void reset_zero(std::size_t n) { reset(n, true); }
    /// n elements of unspecified value: write before reading.
    void reset_raw(std::size_t n) { reset(n, false); }

    std::size_t size() const { return n_; }
    T& operator[](std::size_t i) { return p_.get()[i]; }
    const T& operator[](std::size_t i) const { return p_.get()[i]; }
    T* data() { return p_.get(); }
    const T* data() const { return p_.get(); }

  private:
    struct Free {
        void operator()(T* p) const { std::free(p); }
    };
    void reset(std::size_t n, bool zero) {
        p_.reset();
        n_ = 0;
        void* m = zero ? std::calloc(n == 0 ? 1 : n, sizeof(T))
                       : std::malloc((n == 0 ? 1 : n) * sizeof(T));
        if (m == nullptr) throw std::bad_alloc();
        p_.reset(static_cast<T*>(m));
        n_ = n;
    }
    std::unique_ptr<T, Free> p_;
    std::size_t n_ = 0;
};

}  // namespace saco::detail
