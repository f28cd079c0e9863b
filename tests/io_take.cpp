// The .take format: round trip of real recordings at storage precision, size
// per hand frame, recovery from a torn tail and from a damaged chunk in the
// middle, and located header errors (truncated, bad magic, newer version).
#include "test_util.hpp"

#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

using namespace rosemotion;

namespace {

Take corpus_take(const std::string& file) { return read_leap_recording(testutil::data("corpus/leap/" + file)); }

TakeMetadata test_metadata(const std::string& source) {
    TakeMetadata m;
    m.source = source;
    m.device = "test device";
    m.hand = "both";
    m.fps_setting = 0;
    m.nominal_rate_hz = 57;
    m.start_unix_us = 1700000000123456;
    m.start_time = iso8601_utc(m.start_unix_us);
    m.host = "testhost";
    m.writer = "rosemotion test";
    return m;
}

// Writes `take` as a take file, one flush (chunk) every `per_chunk` frames.
// Without `close`, returns the file as it is before the writer closes it (a
// recording that was killed).
std::string write_take(const std::string& path, const Take& take, std::size_t per_chunk, bool close = true) {
    TakeWriterOptions o;
    o.flush_period_ms = 60000;  // chunks only where the test flushes
    o.overwrite = true;
    TakeWriter w(path, test_metadata("replay:" + take.info.source), o);
    for (std::size_t i = 0; i < take.frames.size(); ++i) {
        w.append(take.frames[i]);
        if ((i + 1) % per_chunk == 0) w.flush();
    }
    w.add_event({123, "tracker: tracking"});
    if (close) {
        TakeEnd e;
        e.stop_reason = "source ended";
        e.frames_from_source = static_cast<std::int64_t>(take.frames.size());
        e.frames_recorded = e.frames_from_source;
        w.close(e);
        return {};
    }
    w.flush();
    return read_file(path);
}

void check_same_frames(const std::vector<Frame>& a, const std::vector<Frame>& b, std::size_t offset_b = 0) {
    for (std::size_t i = 0; i < a.size(); ++i) {
        const Frame& x = a[i];
        const Frame& y = b[i + offset_b];
        REQUIRE(x.id == y.id);
        REQUIRE(x.timestamp_us == y.timestamp_us);
        REQUIRE(x.hands.size() == y.hands.size());
        for (std::size_t h = 0; h < x.hands.size(); ++h) {
            const Hand& p = x.hands[h];
            const Hand& q = y.hands[h];
            REQUIRE(p.id == q.id);
            REQUIRE(p.type == q.type);
            REQUIRE(p.palm.position == q.palm.position);
            REQUIRE(p.arm.basis == q.arm.basis);
            for (int f = 0; f < 5; ++f)
                for (int bone = 0; bone < 4; ++bone) {
                    REQUIRE(p.digits[f].bones[bone].prev_joint == q.digits[f].bones[bone].prev_joint);
                    REQUIRE(p.digits[f].bones[bone].next_joint == q.digits[f].bones[bone].next_joint);
                    REQUIRE(p.digits[f].bones[bone].basis == q.digits[f].bones[bone].basis);
                }
        }
    }
}

struct ChunkPos {
    std::size_t offset, size;
    std::uint16_t type;
    std::uint32_t count;
};
// Walks the chunk headers of an intact file (independent of the reader).
std::vector<ChunkPos> chunks_of(const std::string& bytes) {
    std::uint32_t meta = 0;
    std::memcpy(&meta, bytes.data() + 20, 4);
    std::vector<ChunkPos> v;
    std::size_t pos = 64 + meta;
    while (pos + 24 <= bytes.size()) {
        ChunkPos c;
        c.offset = pos;
        std::memcpy(&c.type, bytes.data() + pos + 4, 2);
        std::uint32_t size = 0;
        std::memcpy(&size, bytes.data() + pos + 8, 4);
        std::memcpy(&c.count, bytes.data() + pos + 12, 4);
        c.size = 24 + size;
        v.push_back(c);
        pos += c.size;
    }
    return v;
}

}  // namespace

TEST_CASE("take: a real recording round-trips at storage precision, under 1.2 KB per hand frame") {
    for (std::string file : {"pinch-57fps.json.lz", "HandSplay-110fps.json.lz", "grab.json.lz", "wave.json.lz"}) {
        CAPTURE(file);
        Take src = corpus_take(file);
        std::string path = testutil::scratch_dir("take-roundtrip") + "/t.take";
        write_take(path, src, 25);
        TakeFileContents c = read_take_file(path);
        CHECK(c.recovery.closed);
        CHECK(c.recovery.problems.empty());
        CHECK(c.recovery.bad_chunks == 0);
        // Only what the frames themselves say (no arm and no carpal positions
        // in the older files: their hand records say so).
        CHECK(c.take.info.warnings.size() ==
              (src.info.arm_estimated ? 1u : 0u) + (src.info.carpals_estimated ? 1u : 0u));
        CHECK(c.take.info.arm_estimated == src.info.arm_estimated);
        CHECK(c.take.info.carpals_estimated == src.info.carpals_estimated);
        REQUIRE(c.take.frames.size() == src.frames.size());
        // Exactly what at_take_precision gives...
        check_same_frames(c.take.frames, at_take_precision(src).frames);
        // ...which is the recording to float precision.
        double worst_pos = 0, worst_basis = 0;
        std::size_t hand_frames = 0;
        for (std::size_t i = 0; i < src.frames.size(); ++i)
            for (std::size_t h = 0; h < src.frames[i].hands.size(); ++h) {
                ++hand_frames;
                const Hand& a = src.frames[i].hands[h];
                const Hand& b = c.take.frames[i].hands[h];
                CHECK(determinant(a.digits[1].bones[1].basis) * determinant(b.digits[1].bones[1].basis) > 0);
                for (int f = 0; f < 5; ++f)
                    for (int bone = 0; bone < 4; ++bone) {
                        worst_pos = std::max(
                            worst_pos, norm(a.digits[f].bones[bone].prev_joint - b.digits[f].bones[bone].prev_joint));
                        for (int r = 0; r < 3; ++r)
                            for (int col = 0; col < 3; ++col)
                                worst_basis = std::max(worst_basis, std::fabs(a.digits[f].bones[bone].basis[r][col] -
                                                                              b.digits[f].bones[bone].basis[r][col]));
                    }
            }
        CHECK(worst_pos < 1e-3);
        // Bases in the recordings are printed to a few decimals, so they are
        // orthonormal only to ~1e-4; the quaternion keeps the rotation.
        CHECK(worst_basis < 2e-3);
        double per_hand = static_cast<double>(std::filesystem::file_size(path)) / static_cast<double>(hand_frames);
        MESSAGE(file << ": " << per_hand << " bytes per hand frame");
        CHECK(per_hand <= 1200);
        CHECK(c.metadata.source == "replay:" + src.info.source);
        CHECK(c.metadata.start_time == "2023-11-14T22:13:20.123456Z");
        CHECK(c.metadata.host == "testhost");
        REQUIRE(c.events.size() == 1);
        CHECK(c.events[0].text == "tracker: tracking");
        REQUIRE(c.end.has_value());
        CHECK(c.end->stop_reason == "source ended");
    }
}

TEST_CASE("take: left-hand (mirrored) bases keep their handedness") {
    Take src = corpus_take("HandSplay-110fps.json.lz");
    bool left = false;
    for (auto& f : src.frames)
        for (auto& h : f.hands)
            if (h.type == HandType::Left) left = true;
    if (!left) {
        // Make one: mirror the right hand (legacy left bases have det -1).
        const Mat3 M{{{-1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
        for (auto& f : src.frames)
            for (auto& h : f.hands) {
                h.type = HandType::Left;
                for (auto& d : h.digits)
                    for (auto& b : d.bones) {
                        b.prev_joint = M * b.prev_joint;
                        b.next_joint = M * b.next_joint;
                        b.basis = M * b.basis;
                    }
            }
    }
    Take back = at_take_precision(src);
    for (std::size_t i = 0; i < src.frames.size(); ++i)
        for (std::size_t h = 0; h < src.frames[i].hands.size(); ++h) {
            const Hand& a = src.frames[i].hands[h];
            const Hand& b = back.frames[i].hands[h];
            for (int f = 0; f < 5; ++f)
                for (int bone = 1; bone < 4; ++bone) {
                    double da = determinant(a.digits[f].bones[bone].basis);
                    double db = determinant(b.digits[f].bones[bone].basis);
                    REQUIRE(da * db > 0);
                    if (a.type == HandType::Left) REQUIRE(db < 0);
                }
        }
}

TEST_CASE("take: convert and info read a take like a recording") {
    Take src = corpus_take("pinch-57fps.json.lz");
    std::string dir = testutil::scratch_dir("take-cli");
    write_take(dir + "/p.take", src, 40);
    auto r = testutil::run({testutil::exe(), "info", dir + "/p.take"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("rosemotion take (format version 1)") != std::string::npos);
    CHECK(r.out.find("frames:     133") != std::string::npos);
    CHECK(r.out.find("complete take: 133 frames") != std::string::npos);
    CHECK(r.out.find("stopped:    source ended") != std::string::npos);
    r = testutil::run({testutil::exe(), "convert", dir + "/p.take", dir + "/p.csv"});
    REQUIRE(r.exit_code == 0);
    r = testutil::run({testutil::exe(), "convert", testutil::data("corpus/leap/pinch-57fps.json.lz"), dir + "/o.csv"});
    REQUIRE(r.exit_code == 0);
    // Angles from the take equal those of the recording to storage precision.
    SolveResult a = solve(src, {});
    SolveResult b = solve(read_take_file(dir + "/p.take").take, {});
    REQUIRE(a.frames() == b.frames());
    double worst = 0;
    for (std::size_t i = 0; i < a.angles_deg.size(); ++i)
        worst = std::max(worst, std::fabs(a.angles_deg[i] - b.angles_deg[i]));
    CHECK(worst < 0.05);
    MESSAGE("largest angle difference recording vs take: " << worst << " deg");
}

TEST_CASE("take: a torn tail is dropped and everything before it recovered") {
    Take src = corpus_take("pinch-57fps.json.lz");
    std::string dir = testutil::scratch_dir("take-torn");
    std::string bytes = write_take(dir + "/full.take", src, 10, /*close=*/false);
    auto chunks = chunks_of(bytes);
    // Frame chunks of 10 frames, the last of 3, plus one event chunk.
    REQUIRE(chunks.size() >= 14);
    TakeFileContents whole = parse_take_file(bytes, "full.take");
    CHECK_FALSE(whole.recovery.closed);
    CHECK(whole.take.frames.size() == 133);
    CHECK(whole.recovery.summary().find("interrupted take") == 0);
    // Cut inside the payload of the 6th chunk and inside the header of the 7th.
    const ChunkPos& c6 = chunks[5];
    for (std::size_t cut : {c6.offset + 24 + 100, c6.offset + 10, c6.offset}) {
        CAPTURE(cut);
        TakeFileContents c = parse_take_file(std::string_view(bytes).substr(0, cut), "cut.take");
        std::size_t expect = 0;
        for (std::size_t k = 0; k < 5; ++k)
            if (chunks[k].type == 1) expect += chunks[k].count;
        CHECK(c.take.frames.size() == expect);
        check_same_frames(c.take.frames, at_take_precision(src).frames);
        if (cut != c6.offset) {
            REQUIRE(c.recovery.problems.size() == 1);
            CHECK(c.recovery.problems[0].find("torn tail at byte " + std::to_string(c6.offset)) == 0);
        } else {
            CHECK(c.recovery.problems.empty());
        }
        CHECK(c.recovery.bytes_used == static_cast<std::int64_t>(c6.offset));
        CHECK_FALSE(c.take.info.warnings.empty());
    }
}

TEST_CASE("take: a damaged chunk in the middle is reported and the rest recovered") {
    Take src = corpus_take("pinch-57fps.json.lz");
    std::string dir = testutil::scratch_dir("take-damaged");
    write_take(dir + "/t.take", src, 10);
    const std::string good = read_file(dir + "/t.take");
    auto chunks = chunks_of(good);
    const ChunkPos& mid = chunks[6];
    REQUIRE(mid.type == 1);
    REQUIRE(mid.count == 10);
    SUBCASE("payload byte flipped: checksum catches it, chunk skipped") {
        std::string bad = good;
        bad[mid.offset + 24 + 300] ^= 0x40;
        TakeFileContents c = parse_take_file(bad, "bad.take");
        CHECK(c.recovery.closed);
        CHECK(c.recovery.bad_chunks == 1);
        REQUIRE(c.recovery.problems.size() == 1);
        CHECK(c.recovery.problems[0] == "chunk at byte " + std::to_string(mid.offset) + " (10 frames, " +
                                            std::to_string(mid.size - 24) +
                                            " payload bytes) fails its checksum: skipped");
        REQUIRE(c.take.frames.size() == 123);
        Take ref = at_take_precision(src);
        std::vector<Frame> before(ref.frames.begin(), ref.frames.begin() + 60);
        std::vector<Frame> after(ref.frames.begin() + 70, ref.frames.end());
        check_same_frames(before, c.take.frames);
        check_same_frames(after, c.take.frames, 60);
    }
    SUBCASE("chunk header overwritten: resync on the next marker") {
        std::string bad = good;
        std::memset(bad.data() + mid.offset, 0x55, 24);
        TakeFileContents c = parse_take_file(bad, "bad.take");
        CHECK(c.recovery.bad_chunks == 1);
        REQUIRE(c.recovery.problems.size() == 1);
        CHECK(c.recovery.problems[0].find("damaged chunk header at byte " + std::to_string(mid.offset)) == 0);
        CHECK(c.recovery.problems[0].find("resynchronised on the chunk at byte " + std::to_string(chunks[7].offset)) !=
              std::string::npos);
        CHECK(c.take.frames.size() == 123);
        CHECK(c.take.frames[60].id == src.frames[70].id);
    }
    // And through the command line: info says what was recovered.
    std::string bad = good;
    bad[mid.offset + 24 + 5] ^= 1;
    write_file_atomic(dir + "/bad.take", bad);
    auto r = testutil::run({testutil::exe(), "info", dir + "/bad.take"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("damaged take: recovered 123 frames") != std::string::npos);
    CHECK(r.out.find("fails its checksum") != std::string::npos);
}

TEST_CASE("take: header errors are located and clear") {
    Take src = corpus_take("pinch-57fps.json.lz");
    std::string dir = testutil::scratch_dir("take-errors");
    write_take(dir + "/t.take", src, 50);
    const std::string good = read_file(dir + "/t.take");
    auto expect_error = [&](const std::string& bytes, const std::string& what) {
        CAPTURE(what);
        try {
            parse_take_file(bytes, "x.take");
            FAIL("no error");
        } catch (const InputError& e) {
            CHECK(std::string(e.what()).find("x.take: ") == 0);
            CHECK(std::string(e.what()).find(what) != std::string::npos);
        }
    };
    expect_error(good.substr(0, 40), "truncated take header: the file has 40 bytes, the header needs 64");
    std::uint32_t meta = 0;
    std::memcpy(&meta, good.data() + 20, 4);
    expect_error(good.substr(0, 64 + meta / 2), "runs past the end of the file");
    std::string magic = good;
    magic[1] = 'X';
    expect_error(magic, "not a rosemotion take: bad magic at byte 0");
    std::string newer = good;
    newer[8] = 7;
    expect_error(newer,
                 "written by a newer version of rosemotion (take format version 7 at byte 8; this build "
                 "reads up to version 1)");
    std::string hand_size = good;
    hand_size[16] = 0x10;
    expect_error(hand_size, "hand record size");
    std::string meta_bad = good;
    meta_bad[64 + 3] ^= 0x20;
    expect_error(meta_bad, "take header checksum mismatch");
    // The command line: exit 2, the message names the file.
    write_file_atomic(dir + "/newer.take", newer);
    auto r = testutil::run({testutil::exe(), "info", dir + "/newer.take"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(dir + "/newer.take: written by a newer version of rosemotion") != std::string::npos);
    r = testutil::run({testutil::exe(), "convert", dir + "/newer.take", dir + "/o.bvh"});
    CHECK(r.exit_code == 2);
    CHECK_FALSE(std::filesystem::exists(dir + "/o.bvh"));
}
