// FrameStore and TrackCache: the store gives back the take it was built from
// (to its documented precision), a cache pushed frame by frame equals the
// batch cache bit for bit, and a solve over a list of source frames equals
// the solve of the take cut to those frames.
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "model/frame_store.hpp"
#include "solve/solver.hpp"
#include "solve/track_cache.hpp"
#include "test_util.hpp"
#include "util/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <vector>

using namespace rosemotion;

namespace {

// pinch-57fps with a left hand added to most frames (the right hand's data
// under the left type; every 7th frame has none), and a frame without hands.
Take two_hand_take() {
    Take t = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    for (std::size_t i = 0; i < t.frames.size(); ++i) {
        Frame& f = t.frames[i];
        if (f.hands.empty() || i % 7 == 3) continue;
        Hand left = f.hands.front();
        left.type = HandType::Left;
        left.id += 1000;
        f.hands.insert(f.hands.begin(), left);
    }
    t.frames[5].hands.clear();
    return t;
}

bool same_bits(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

void check_same_hand(const Hand& a, const Hand& b) {
    CHECK(a.id == b.id);
    CHECK(a.type == b.type);
    CHECK(a.has_fingers == b.has_fingers);
    CHECK(a.has_arm == b.has_arm);
    CHECK(a.confidence == b.confidence);
    CHECK(a.pinch_strength == b.pinch_strength);
    CHECK(a.grab_strength == b.grab_strength);
    CHECK(same_bits(&a.palm, &b.palm, sizeof a.palm));
    CHECK(same_bits(&a.arm, &b.arm, sizeof a.arm));
    for (int f = 0; f < 5; ++f) {
        CHECK(a.digits[f].extended == b.digits[f].extended);
        CHECK(same_bits(a.digits[f].bones, b.digits[f].bones, sizeof a.digits[f].bones));
    }
}

void check_same_take(const Take& a, const Take& b) {
    REQUIRE(a.frames.size() == b.frames.size());
    for (std::size_t i = 0; i < a.frames.size(); ++i) {
        const Frame& x = a.frames[i];
        const Frame& y = b.frames[i];
        CHECK(x.id == y.id);
        CHECK(x.timestamp_us == y.timestamp_us);
        CHECK(x.host_time_us == y.host_time_us);
        CHECK(x.frame_rate == y.frame_rate);
        REQUIRE(x.hands.size() == y.hands.size());
        for (std::size_t h = 0; h < x.hands.size(); ++h) check_same_hand(x.hands[h], y.hands[h]);
    }
}

void check_same_cache(const TrackCache& a, const TrackCache& b) {
    REQUIRE(a.frames() == b.frames());
    for (int f = 0; f < a.frames(); ++f) CHECK(a.timestamp_us(f) == b.timestamp_us(f));
    for (HandType side : {HandType::Left, HandType::Right}) {
        REQUIRE(a.rows(side) == b.rows(side));
        for (int f = 0; f < a.frames(); ++f) CHECK(a.row_of(side, f) == b.row_of(side, f));
        for (int r = 0; r < a.rows(side); ++r) {
            CHECK(a.source_frame(side, r) == b.source_frame(side, r));
            CHECK(a.has_arm(side, r) == b.has_arm(side, r));
            CHECK(same_bits(a.bases(side, r).data(), b.bases(side, r).data(), sizeof(Mat3) * kHandNodes));
            CHECK(same_bits(a.positions(side, r).data(), b.positions(side, r).data(), sizeof(Vec3) * kHandNodes));
            CHECK(a.elbow(side, r) == b.elbow(side, r));
        }
    }
}

void check_same_solve(const SolveResult& a, const SolveResult& b) {
    REQUIRE(a.frames() == b.frames());
    CHECK(a.fps == b.fps);
    CHECK(a.times_s == b.times_s);
    CHECK(a.track.timestamps_us == b.track.timestamps_us);
    CHECK(a.track.arm_estimated == b.track.arm_estimated);
    REQUIRE(a.angles_deg.size() == b.angles_deg.size());
    CHECK(same_bits(a.angles_deg.data(), b.angles_deg.data(), a.angles_deg.size() * sizeof(double)));
    REQUIRE(a.skeleton.joints.size() == b.skeleton.joints.size());
    for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
        CHECK(a.skeleton.joints[j].name == b.skeleton.joints[j].name);
        CHECK(a.skeleton.joints[j].offset == b.skeleton.joints[j].offset);
    }
    for (int f = 0; f < a.frames(); ++f) {
        auto pa = a.track.positions[static_cast<std::size_t>(f)];
        auto pb = b.track.positions[static_cast<std::size_t>(f)];
        CHECK(same_bits(pa.data(), pb.data(), sizeof pa));
    }
}

}  // namespace

TEST_CASE("frame store: a double store gives back the take it was built from, bit for bit") {
    const Take take = two_hand_take();
    Take copy = take;
    auto store = FrameStore::from_take(std::move(copy));
    CHECK(store->precision() == FrameStore::Precision::Double);
    REQUIRE(store->frames() == static_cast<int>(take.frames.size()));
    check_same_take(store->take(), take);
    CHECK(store->info().source == take.info.source);
    // The per-hand queries agree with the hands.
    for (int f = 0; f < store->frames(); ++f) {
        const Frame& fr = take.frames[static_cast<std::size_t>(f)];
        REQUIRE(store->hand_count(f) == static_cast<int>(fr.hands.size()));
        for (int h = 0; h < store->hand_count(f); ++h) {
            CHECK(store->hand_type(f, h) == fr.hands[static_cast<std::size_t>(h)].type);
            CHECK(store->confidence(f, h) == fr.hands[static_cast<std::size_t>(h)].confidence);
            CHECK(store->hand_id(f, h) == fr.hands[static_cast<std::size_t>(h)].id);
        }
        CHECK(store->has_hand(f, HandType::Left) == (!fr.hands.empty() && fr.hands.front().type == HandType::Left));
        CHECK(store->has_hand(f, HandType::Right) == !fr.hands.empty());
    }
    CHECK(store->duration_s() == take.duration_s());
}

TEST_CASE("frame store: a float store holds the take at .take precision, and a .take reads into the same store") {
    const Take take = two_hand_take();
    Take copy = take;
    auto store = FrameStore::from_take(std::move(copy), FrameStore::Precision::Float);
    CHECK(store->precision() == FrameStore::Precision::Float);
    Take expect = at_take_precision(take);
    // The frame rate is float32 in a record.
    for (auto& f : expect.frames) f.frame_rate = static_cast<float>(f.frame_rate);
    check_same_take(store->take(), expect);
    CHECK(store->memory_bytes() < take.frames.size() * 1000 + 2 * take.frames.size() * sizeof(TakeHandRecord));

    const std::string path = testutil::scratch_dir("frame-store") + "/two.take";
    {
        TakeMetadata meta;
        meta.source = "test";
        TakeWriter w(path, meta);
        for (const Frame& f : take.frames) w.append(f);
        w.close(TakeEnd{"test", 0, 0, static_cast<std::int64_t>(take.frames.size()), 0, 0, ""});
    }
    auto read = read_frame_store(path);
    CHECK(read->precision() == FrameStore::Precision::Float);
    const Take via_take = read_take_file(path).take;
    check_same_take(read->take(), via_take);
    CHECK(read->info().format == via_take.info.format);
    CHECK(read->info().warnings == via_take.info.warnings);
}

TEST_CASE("track cache: pushing frame by frame equals the batch build, bit for bit") {
    const Take take = two_hand_take();
    for (auto precision : {FrameStore::Precision::Double, FrameStore::Precision::Float}) {
        Take copy = take;
        auto store = FrameStore::from_take(std::move(copy), precision);
        auto batch = TrackCache::build(store);
        auto pushed = TrackCache::create(store->info().source);
        for (int f = 0; f < store->frames(); ++f) pushed->push(*store, f);
        check_same_cache(*batch, *pushed);
        auto pushed_frames = TrackCache::create();
        for (int f = 0; f < store->frames(); ++f) pushed_frames->push(store->frame(f));
        check_same_cache(*batch, *pushed_frames);
        // A Float store is referenced, its rows decoded when read (a few
        // bytes a row); a Double store's rows are owned (27 bases and
        // positions a row).
        const std::size_t rows = static_cast<std::size_t>(batch->rows(HandType::Left) + batch->rows(HandType::Right));
        CHECK(batch->referenced() == (precision == FrameStore::Precision::Float));
        CHECK(!pushed->referenced());
        if (batch->referenced()) {
            CHECK(batch->memory_bytes() < rows * 64);
            CHECK_THROWS_AS(batch->push(store->frame(0)), std::logic_error);
        } else {
            CHECK(batch->memory_bytes() >= rows * kHandNodes * (sizeof(Mat3) + sizeof(Vec3)));
        }
        CHECK(batch->rows(HandType::Right) == store->frames() - 1);
        CHECK(batch->rows(HandType::Left) > 0);
        CHECK(batch->rows(HandType::Left) < batch->rows(HandType::Right));
    }
    // From the take itself (no store): the same cache as from a double store.
    Take copy = take;
    check_same_cache(*TrackCache::build(take), *TrackCache::build(FrameStore::from_take(std::move(copy))));
}

TEST_CASE("track cache: node positions read straight from a store equal the cache's, both precisions") {
    const Take take = two_hand_take();
    for (auto precision : {FrameStore::Precision::Double, FrameStore::Precision::Float}) {
        Take copy = take;
        auto store = FrameStore::from_take(std::move(copy), precision);
        auto cache = TrackCache::build(store);
        int compared = 0;
        for (int f = 0; f < store->frames(); ++f)
            for (HandType side : {HandType::Left, HandType::Right}) {
                const int h = store->find_hand(f, side);
                if (h < 0) continue;
                Vec3 pos[kHandNodes];
                hand_node_positions(*store, f, h, pos);
                CHECK(same_bits(pos, cache->positions(side, cache->row_of(side, f)).data(), sizeof pos));
                ++compared;
            }
        CHECK(compared == cache->rows(HandType::Left) + cache->rows(HandType::Right));
    }
}

TEST_CASE("solver: the streamed motion (header and rows) is to_motion's, both channel modes") {
    const Take take = two_hand_take();
    for (auto channels : {BvhChannels::Rotation, BvhChannels::Position}) {
        const SolveResult r = solve(take, SolveOptions{});
        const Motion whole = to_motion(r, channels);
        const Motion header = motion_header(r, channels);
        CHECK(header.values.empty());
        CHECK(header.frames == whole.frames);
        REQUIRE(header.skeleton.joints.size() == whole.skeleton.joints.size());
        for (std::size_t j = 0; j < whole.skeleton.joints.size(); ++j)
            CHECK(header.skeleton.joints[j].offset == whole.skeleton.joints[j].offset);
        const std::size_t nch = static_cast<std::size_t>(whole.skeleton.channel_count());
        std::vector<double> rows(nch * 10);
        for (int first = 0; first < whole.frames; first += 10) {
            const int n = std::min(10, whole.frames - first);
            motion_rows(r, channels, header, first, n, rows.data());
            CHECK(same_bits(rows.data(), whole.values.data() + static_cast<std::size_t>(first) * nch,
                            n * nch * sizeof(double)));
        }
    }
}

TEST_CASE("solve over a list of source frames equals the solve of the take cut to those frames") {
    const Take take = two_hand_take();
    auto cache = TrackCache::build(take);
    // A clip: frames 40..90, then 10..30 (played after), then 100..end.
    std::vector<int> list;
    for (int f = 40; f <= 90; ++f) list.push_back(f);
    for (int f = 10; f <= 30; ++f) list.push_back(f);
    for (int f = 100; f < static_cast<int>(take.frames.size()); ++f) list.push_back(f);
    Take cut;
    cut.info = take.info;
    for (int f : list) cut.frames.push_back(take.frames[static_cast<std::size_t>(f)]);
    for (HandType hand : {HandType::Right, HandType::Left})
        for (auto mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal})
            for (double fps : {0.0, 30.0}) {
                SolveOptions opt;
                opt.hand = hand;
                opt.reference = mode;
                opt.fps = fps;
                opt.range_first = fps > 0 ? 2 : 0;
                opt.range_last = fps > 0 ? 40 : 0;
                INFO(to_string(hand) << " " << to_string(mode) << " fps " << fps);
                SolveResult on_list = solve(*cache, list, opt);
                SolveResult on_cut = solve(cut, opt);
                check_same_solve(on_list, on_cut);
                // Source frame indices name the store's frames.
                for (int i = 0; i < on_list.frames(); ++i)
                    CHECK(list[static_cast<std::size_t>(on_cut.track.source_frames[static_cast<std::size_t>(i)])] ==
                          on_list.track.source_frames[static_cast<std::size_t>(i)]);
            }
    // The whole take: solve(take) is the cache over every frame.
    SolveOptions opt;
    check_same_solve(solve(*cache, all_source_frames(cache->frames()), opt), solve(take, opt));
    // No frame with the hand: the error names the source.
    std::vector<int> none = {5};
    CHECK_THROWS_WITH_AS(solve(*cache, none, opt), doctest::Contains("no frame holds a right hand"), InputError);
}
