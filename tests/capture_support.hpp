// Shared checks of the capture tests.
#pragma once

#include "formats/take/take_file.hpp"
#include "model/hand.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <vector>

namespace testutil {

/// `got` (frames that came through a source and a take) equals `file` (the
/// recording at take precision): ids, device timestamps, a host time on every
/// frame, and every hand record byte for byte.
inline void require_same_records(const std::vector<rosemotion::Frame>& got, const rosemotion::Take& file) {
    REQUIRE(got.size() == file.frames.size());
    for (std::size_t i = 0; i < file.frames.size(); ++i) {
        const rosemotion::Frame& a = got[i];
        const rosemotion::Frame& b = file.frames[i];
        REQUIRE(a.id == b.id);
        REQUIRE(a.timestamp_us == b.timestamp_us);
        REQUIRE(a.host_time_us > 0);
        REQUIRE(a.hands.size() == b.hands.size());
        for (std::size_t h = 0; h < a.hands.size(); ++h) {
            rosemotion::TakeHandRecord x, y;
            rosemotion::encode_hand(a.hands[h], x);
            rosemotion::encode_hand(b.hands[h], y);
            REQUIRE(std::memcmp(&x, &y, sizeof x) == 0);
        }
    }
}

}  // namespace testutil
