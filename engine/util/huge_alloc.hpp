// An allocator for the large arrays of a take (FrameStore records, TrackCache
// rows): blocks of 4 MB and more are mapped directly and marked for
// transparent huge pages (madvise), so filling 100s of MB takes 2 MB page
// faults instead of 4 kB ones (on a virtual machine each fault costs ~10 us:
// 0.8 s of system time for a 10-minute take before). Smaller blocks come
// from operator new. Memory is returned to the system on deallocate.
#pragma once

#include <sys/mman.h>
#include <cstddef>
#include <new>

namespace rosemotion {

template <class T>
struct HugePageAllocator {
    using value_type = T;
    static constexpr std::size_t kDirect = std::size_t{4} << 20;
    static constexpr std::size_t kHuge = std::size_t{2} << 20;

    HugePageAllocator() noexcept = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

    T* allocate(std::size_t n) {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kDirect) return static_cast<T*>(::operator new(bytes));
        const std::size_t len = round_up(bytes);
        void* p = ::mmap(nullptr, len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        ::madvise(p, len, MADV_HUGEPAGE);
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t n) noexcept {
        const std::size_t bytes = n * sizeof(T);
        if (bytes < kDirect)
            ::operator delete(p);
        else
            ::munmap(p, round_up(bytes));
    }
    template <class U>
    bool operator==(const HugePageAllocator<U>&) const noexcept {
        return true;
    }

private:
    static std::size_t round_up(std::size_t b) { return (b + kHuge - 1) / kHuge * kHuge; }
};

}  // namespace rosemotion
