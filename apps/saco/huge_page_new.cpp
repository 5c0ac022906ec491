// The saco executable's operator new: blocks of 1 MiB and more are mapped in whole 2 MiB pages,
// marked for transparent huge pages (Linux, THP "madvise" or "always").
//
// Why: a one-shot query on a site map allocates a handful of per-cell buffers (the decoded grid,
// its unknown mask, the planning copy, the cost layer, the search's padded grid), each ~1.4 MB on
// a 1.4 M-cell map, and touches all of each. In 4 KiB pages that is 337 faults a buffer; on the
// virtual machines saco is measured on, a fault costs ~2.5 us, so a 1.38 MB buffer took 0.85 ms to
// fault in and one 2 MiB huge page 0.08 ms (docs/performance.md, "Where a query's time goes").
// The five buffers of the office query were 4 ms of its 12 ms. glibc's own switch for this
// (GLIBC_TUNABLES=glibc.malloc.hugetlb=1) is read from the environment at start-up only.
//
// Everything else goes to malloc as before; a mapping that fails (an address-space limit) falls
// back to malloc too, so running out of memory behaves as it did (the new-handler loop, then
// std::bad_alloc). A block's resident size is rounded up to 2 MiB where huge pages are in use:
// at most one extra page a block.
//
// Not under the sanitizers, whose own operator new tracks every block. The modules loaded at
// run time (pictures, the server) keep the C++ runtime's own operator new: the executable
// exports none, and what passes between them (const references, error strings written by the
// module) is always freed by the side that allocated it.

#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define SACO_NO_HUGE_PAGE_NEW
#endif
#endif
#else
#define SACO_NO_HUGE_PAGE_NEW
#endif

#ifndef SACO_NO_HUGE_PAGE_NEW

#include <sys/mman.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace {

constexpr std::size_t kHuge = std::size_t{2} << 20;
constexpr std::size_t kMinBytes = std::size_t{1} << 20;
// The block's first bytes hold its mapped size; what the caller gets starts after them, so a
// mapped block is told from a malloc'd one by its offset in its 2 MiB page, then by the table.
constexpr std::size_t kHeader = 64;

// The live mapped blocks' addresses. A delete whose pointer sits kHeader bytes into a 2 MiB page
// looks here (a malloc'd block can sit there too, about one in 131,072); every other delete goes
// straight to free. Full (more than kSlots large blocks alive): later ones come from malloc.
constexpr std::size_t kSlots = 1024;
std::atomic<std::uintptr_t> g_mapped[kSlots];

bool remember(std::uintptr_t p) {
    for (auto& slot : g_mapped) {
        std::uintptr_t empty = 0;
        if (slot.load(std::memory_order_relaxed) == 0 &&
            slot.compare_exchange_strong(empty, p, std::memory_order_relaxed))
            return true;
    }
    return false;
}

bool forget(std::uintptr_t p) {
    for (auto& slot : g_mapped) {
        std::uintptr_t mine = p;
        if (slot.load(std::memory_order_relaxed) == p &&
            slot.compare_exchange_strong(mine, 0, std::memory_order_relaxed))
            return true;
    }
    return false;
}

void* map_huge(std::size_t bytes) {
    if (bytes < kMinBytes || bytes > (std::size_t{1} << 46)) return nullptr;
    const std::size_t size = (bytes + kHeader + kHuge - 1) / kHuge * kHuge;
    // Map one page more than needed, then cut the unaligned head and the tail off.
    void* m = mmap(nullptr, size + kHuge, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1,
                   0);
    if (m == MAP_FAILED) return nullptr;
    const auto raw = reinterpret_cast<std::uintptr_t>(m);
    const std::uintptr_t base = (raw + kHuge - 1) & ~(kHuge - 1);
    if (base > raw) munmap(m, base - raw);
    if (base + size < raw + size + kHuge) munmap(reinterpret_cast<void*>(base + size),
                                                 raw + size + kHuge - (base + size));
    auto* b = reinterpret_cast<void*>(base);
#ifdef MADV_HUGEPAGE
    madvise(b, size, MADV_HUGEPAGE);
#endif
    if (!remember(base + kHeader)) {
        munmap(b, size);
        return nullptr;
    }
    *static_cast<std::size_t*>(b) = size;
    return reinterpret_cast<void*>(base + kHeader);
}

bool unmap_huge(void* p) {
    const auto u = reinterpret_cast<std::uintptr_t>(p);
    if ((u & (kHuge - 1)) != kHeader || !forget(u)) return false;
    void* base = reinterpret_cast<void*>(u - kHeader);
    munmap(base, *static_cast<std::size_t*>(base));
    return true;
}

void* allocate(std::size_t bytes) {
    if (void* p = map_huge(bytes)) return p;
    for (;;) {
        if (void* p = std::malloc(bytes == 0 ? 1 : bytes)) return p;
        std::new_handler handler = std::get_new_handler();
        if (handler == nullptr) throw std::bad_alloc();
        handler();
    }
}

void release(void* p) noexcept {
    if (p != nullptr && !unmap_huge(p)) std::free(p);
}

}  // namespace

// The array and nothrow forms of libstdc++ call these; the aligned forms keep their own
// (aligned_alloc and free), which these never see.
void* operator new(std::size_t bytes) { return allocate(bytes); }
void* operator new[](std::size_t bytes) { return allocate(bytes); }
void operator delete(void* p) noexcept { release(p); }
void operator delete[](void* p) noexcept { release(p); }
void operator delete(void* p, std::size_t) noexcept { release(p); }
void operator delete[](void* p, std::size_t) noexcept { release(p); }

#endif  // SACO_NO_HUGE_PAGE_NEW
