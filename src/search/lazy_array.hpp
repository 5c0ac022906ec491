#pragma once
// Internal: a fixed-size array of trivially copyable values whose memory is taken from the
// system only where it is written. A search's per-cell tables (g, parent, stamps) are read only
// at cells the search has stamped, so a query pays for the cells it touches, not for the map:
// zeroed arrays come from calloc (large ones are fresh zero pages, mapped on first touch),
// unspecified ones from malloc. Arrays of 4 MiB and more are mapped directly, and on request
// marked for transparent huge pages where the system has them (Linux, THP "madvise"): a search
// that walks across a large map then takes one fault per 2 MiB instead of one per 4 KiB (on a
// 1.44 M-cell map, a diagonal A* query spent more time faulting pages in than searching). Such
// an array (from 2 MiB on) is mapped at a 2 MiB boundary in whole 2 MiB pages: a mapping that
// starts or ends inside one would have those parts in 4 KiB pages.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace saco::detail {

template <class T>
class LazyArray {
    static_assert(std::is_trivially_copyable_v<T>);

  public:
    /// n elements, all zero bits. `huge`: back a large array with transparent huge pages, for
    /// tables a query touches along long lines across the map (one fault per 2 MiB; the pages
    /// it touches count whole in the resident memory).
    void reset_zero(std::size_t n, bool huge = false) { reset(n, true, huge); }
    /// n elements of unspecified value: write before reading.
    void reset_raw(std::size_t n, bool huge = false) { reset(n, false, huge); }

    std::size_t size() const { return n_; }
    T& operator[](std::size_t i) { return p_.get()[i]; }
    const T& operator[](std::size_t i) const { return p_.get()[i]; }
    T* data() { return p_.get(); }
    const T* data() const { return p_.get(); }

  private:
#if defined(__linux__)
    static std::size_t round_up(std::size_t bytes) {
        return (bytes + kHugePage - 1) / kHugePage * kHugePage;
    }
    static void* map(std::size_t bytes) {
        void* m = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (m == MAP_FAILED) throw std::bad_alloc();
        return m;
    }
    // Whole 2 MiB pages at a 2 MiB boundary: one page more is mapped, then the unaligned head
    // and the tail are cut off.
    static void* map_huge(std::size_t bytes) {
        const std::size_t size = round_up(bytes);
        if (size < bytes || size + kHugePage < size) throw std::bad_alloc();
        auto* raw = static_cast<char*>(map(size + kHugePage));
        const auto at = reinterpret_cast<std::uintptr_t>(raw);
        const std::size_t head = (kHugePage - at % kHugePage) % kHugePage;
        if (head > 0) munmap(raw, head);
        munmap(raw + head + size, kHugePage - head);  // head < kHugePage: a tail is always left
        char* m = raw + head;
#ifdef MADV_HUGEPAGE
        madvise(m, size, MADV_HUGEPAGE);
#endif
        return m;
    }
#endif
    static constexpr std::size_t kMapped = std::size_t{4} << 20;
    static constexpr std::size_t kHugePage = std::size_t{2} << 20;

    struct Release {
        std::size_t bytes = 0;  // > 0: mapped, else from malloc
        void operator()(T* p) const {
#if defined(__linux__)
            if (bytes > 0) {
                munmap(p, bytes);
                return;
            }
#endif
            std::free(p);
        }
    };
    void reset(std::size_t n, bool zero, bool huge) {
        p_.reset();
        n_ = 0;
        const std::size_t bytes = (n == 0 ? 1 : n) * sizeof(T);
#if defined(__linux__)
        if (bytes >= kMapped || (huge && bytes >= kHugePage)) {
            // Anonymous mappings are zero pages: both kinds of array come from here.
            void* m = huge ? map_huge(bytes) : map(bytes);
            p_ = std::unique_ptr<T, Release>(static_cast<T*>(m),
                                             Release{huge ? round_up(bytes) : bytes});
            n_ = n;
            return;
        }
#endif
        (void)huge;
        void* m = zero ? std::calloc(n == 0 ? 1 : n, sizeof(T)) : std::malloc(bytes);
        if (m == nullptr) throw std::bad_alloc();
        p_ = std::unique_ptr<T, Release>(static_cast<T*>(m), Release{0});
        n_ = n;
    }
    std::unique_ptr<T, Release> p_;
    std::size_t n_ = 0;
};

}  // namespace saco::detail
