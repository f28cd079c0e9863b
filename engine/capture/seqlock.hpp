// Lock-free publication of a value from one writer thread to any number of
// reader threads (a sequence lock), and a lock-free latency histogram.
//
// Threading contract of Seqlock<T>:
// - exactly one thread calls store() (the writer); it never waits, whatever
//   the readers do (no lock, no retry, no read of reader state);
// - any number of threads call load() / sequence() at any time; a reader
//   retries while a store is in progress, so a reader can be delayed by the
//   writer but never the other way round;
// - every byte is held in std::atomic<std::uint64_t> words (relaxed/acquire/
//   release accesses, no fences), so there is no data race in the C++ sense
//   and ThreadSanitizer has nothing to report. The memory-order argument
//   (H.-J. Boehm, "Can seqlocks get along with programming language memory
//   models?", 2012): the writer makes the counter odd (relaxed), stores the
//   data words with release (so a reader that sees any new word also sees
//   the odd counter), then makes the counter even (release); the reader
//   loads the counter (acquire), the words (acquire), and the counter again:
//   equal and even means it copied one whole value.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <type_traits>

namespace rosemotion::capture {

template <class T>
class Seqlock {
    static_assert(std::is_trivially_copyable_v<T>, "a seqlock holds trivially copyable values");
    static constexpr std::size_t kWords = (sizeof(T) + 7) / 8;

public:
    /// Writer thread only. Publishes the first `bytes` bytes of `value`
    /// (the rest of what readers get is zero); `bytes` <= sizeof(T).
    void store(const T& value, std::size_t bytes = sizeof(T)) {
        const std::uint64_t s = seq_.load(std::memory_order_relaxed);
        seq_.store(s + 1, std::memory_order_relaxed);
        const std::size_t words = (bytes + 7) / 8;
        used_.store(words, std::memory_order_release);
        const unsigned char* p = reinterpret_cast<const unsigned char*>(&value);
        for (std::size_t i = 0; i < words; ++i) {
            std::uint64_t w = 0;
            std::memcpy(&w, p + i * 8, i * 8 + 8 <= sizeof(T) ? 8 : sizeof(T) - i * 8);
            words_[i].store(w, std::memory_order_release);
        }
        seq_.store(s + 2, std::memory_order_release);
    }

    /// Any thread. Copies the last published value into `out`; false (out
    /// untouched) when nothing was published yet. Retries while a store is
    /// in progress.
    bool load(T& out) const {
        alignas(T) unsigned char buf[kWords * 8];
        for (;;) {
            const std::uint64_t s1 = seq_.load(std::memory_order_acquire);
            if (s1 == 0) return false;
            if (s1 & 1) continue;
            std::size_t words = used_.load(std::memory_order_acquire);
            if (words > kWords) words = kWords;
            for (std::size_t i = 0; i < words; ++i) {
                const std::uint64_t w = words_[i].load(std::memory_order_acquire);
                std::memcpy(buf + i * 8, &w, 8);
            }
            const std::uint64_t s2 = seq_.load(std::memory_order_relaxed);
            if (s1 != s2) continue;
            std::memset(buf + words * 8, 0, (kWords - words) * 8);
            std::memcpy(&out, buf, sizeof(T));
            return true;
        }
    }

    /// Any thread. Twice the number of stores so far (odd while one is in
    /// progress): cheap to poll for "is there something new".
    std::uint64_t sequence() const { return seq_.load(std::memory_order_acquire); }

private:
    alignas(64) std::atomic<std::uint64_t> seq_{0};
    std::atomic<std::size_t> used_{0};
    std::array<std::atomic<std::uint64_t>, kWords> words_{};
};

/// A histogram of durations in nanoseconds, log-linear (8 buckets per power
/// of two: about 9 % resolution) from 0 to ~68 s. One writer thread calls
/// record() (a relaxed load and store: no atomic read-modify-write); any
/// thread reads percentiles (a snapshot that may be a few samples behind).
class DurationHistogram {
public:
    static constexpr int kSub = 8, kPowers = 37, kBuckets = kSub * kPowers;

    /// Writer thread only.
    void record(std::int64_t ns) {
        const int b = bucket(ns);
        buckets_[static_cast<std::size_t>(b)].store(
            buckets_[static_cast<std::size_t>(b)].load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        sum_.store(sum_.load(std::memory_order_relaxed) + static_cast<std::uint64_t>(ns < 0 ? 0 : ns),
                   std::memory_order_relaxed);
        if (ns > max_.load(std::memory_order_relaxed)) max_.store(ns, std::memory_order_relaxed);
    }
    std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }
    /// Mean, ns (0 without samples).
    double mean_ns() const {
        const std::uint64_t n = count();
        return n ? static_cast<double>(sum_.load(std::memory_order_relaxed)) / static_cast<double>(n) : 0;
    }
    std::int64_t max_ns() const { return max_.load(std::memory_order_relaxed); }
    /// The upper edge of the bucket holding the p-quantile (0 <= p <= 1), ns;
    /// 0 without samples.
    double percentile_ns(double p) const {
        std::array<std::uint64_t, kBuckets> b;
        std::uint64_t n = 0;
        for (int i = 0; i < kBuckets; ++i)
            n += b[static_cast<std::size_t>(i)] = buckets_[static_cast<std::size_t>(i)].load(std::memory_order_relaxed);
        if (n == 0) return 0;
        const auto want = static_cast<std::uint64_t>(p * static_cast<double>(n - 1)) + 1;
        std::uint64_t seen = 0;
        for (int i = 0; i < kBuckets; ++i) {
            seen += b[static_cast<std::size_t>(i)];
            if (seen >= want) return upper_edge(i);
        }
        return upper_edge(kBuckets - 1);
    }

private:
    static int bucket(std::int64_t ns) {
        if (ns < kSub) return ns < 0 ? 0 : static_cast<int>(ns);
        const auto v = static_cast<std::uint64_t>(ns);
        const int top = 63 - __builtin_clzll(v);  // >= 3
        const int sub = static_cast<int>((v >> (top - 3)) & (kSub - 1));
        const int b = (top - 2) * kSub + sub;
        return b < kBuckets ? b : kBuckets - 1;
    }
    static double upper_edge(int b) {
        if (b < kSub) return b + 1;
        const int top = b / kSub + 2, sub = b % kSub;
        return static_cast<double>((static_cast<std::uint64_t>(kSub + sub + 1)) << (top - 3));
    }
    std::array<std::atomic<std::uint64_t>, kBuckets> buckets_{};
    std::atomic<std::uint64_t> count_{0}, sum_{0};
    std::atomic<std::int64_t> max_{0};
};

}  // namespace rosemotion::capture
