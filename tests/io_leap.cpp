// Leap recording readers: every corpus recording, every container form, the
// quirks of real streams (hand ids, order, missing hands, two hands, left
// hands in both basis conventions) and located errors.
#include "test_util.hpp"

#include "formats/leap/leap_recording.hpp"
#include "formats/leap/lzstring.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace rosemotion;
using json = nlohmann::json;

namespace {

const std::string kPinch = "corpus/leap/pinch-57fps.json";

// Independent re-implementation of leapjs-playback's unpacking, to build
// full v6 frame objects from the packed corpus file.
json unpack_test(const json& keys, const json& vals) {
    json o = json::object();
    for (std::size_t i = 0; i < keys.size(); ++i) {
        if (keys[i].is_string()) {
            o[keys[i].get<std::string>()] = vals[i];
        } else {
            auto it = keys[i].begin();
            if (it.value()[0].is_array()) {
                json arr = json::array();
                for (auto& v : vals[i]) arr.push_back(unpack_test(it.value()[0], v));
                o[it.key()] = arr;
            } else {
                o[it.key()] = unpack_test(it.value(), vals[i]);
            }
        }
    }
    return o;
}

std::vector<json> pinch_frames_unpacked() {
    json doc = json::parse(read_file(testutil::data(kPinch)));
    std::vector<json> out;
    const json& frames = doc["frames"];
    for (std::size_t i = 1; i < frames.size(); ++i) out.push_back(unpack_test(frames[0], frames[i]));
    return out;
}

double max_basis_diff(const Mat3& a, const Mat3& b) {
    double d = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) d = std::max(d, std::fabs(a.m[r][c] - b.m[r][c]));
    return d;
}

void check_same_take(const Take& a, const Take& b) {
    REQUIRE(a.frames.size() == b.frames.size());
    for (std::size_t f = 0; f < a.frames.size(); ++f) {
        REQUIRE(a.frames[f].hands.size() == b.frames[f].hands.size());
        CHECK(a.frames[f].timestamp_us == b.frames[f].timestamp_us);
        for (std::size_t h = 0; h < a.frames[f].hands.size(); ++h) {
            const Hand& x = a.frames[f].hands[h];
            const Hand& y = b.frames[f].hands[h];
            CHECK(x.type == y.type);
            CHECK(x.palm.position == y.palm.position);
            for (int d = 0; d < 5; ++d)
                for (int k = 0; k < 4; ++k) {
                    CHECK(x.digits[d].bones[k].prev_joint == y.digits[d].bones[k].prev_joint);
                    CHECK(max_basis_diff(x.digits[d].bones[k].basis, y.digits[d].bones[k].basis) == 0.0);
                }
        }
    }
}

std::vector<double> solve_angles_of(const Take& t, HandType hand = HandType::Right,
                                    ReferenceMode mode = ReferenceMode::FirstFrame) {
    SolveOptions o;
    o.hand = hand;
    o.reference = mode;
    return solve(t, o).angles_deg;
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
    REQUIRE(a.size() == b.size());
    double d = 0;
    for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
    return d;
}

std::string write_scratch(const std::string& dir, const std::string& name, const std::string& text) {
    std::string p = dir + "/" + name;
    write_file_atomic(p, text);
    return p;
}

// Mirror a v6 hand object (positions x -> -x, legacy bases B' = M B) into a
// left hand; `proper` writes the bases as proper rotations instead (the
// Ultraleap bridge's convention: x axis negated as well).
void mirror_hand_json(json& hand, std::vector<json*>& pointables, bool proper) {
    auto mx = [](json& v) {
        if (v.is_array() && v.size() == 3 && v[0].is_number()) v[0] = -v[0].get<double>();
    };
    hand["type"] = "left";
    for (const char* k : {"direction", "palmNormal", "palmPosition", "palmVelocity", "stabilizedPalmPosition"})
        if (hand.contains(k)) mx(hand[k]);
    for (json* p : pointables) {
        for (const char* k : {"direction", "stabilizedTipPosition", "tipPosition", "tipVelocity", "carpPosition",
                              "mcpPosition", "pipPosition", "dipPosition", "btipPosition"})
            if (p->contains(k)) mx((*p)[k]);
        for (json& bone : (*p)["bases"]) {
            for (json& axis : bone) mx(axis);
            if (proper)
                for (auto& c : bone[0]) c = -c.get<double>();
        }
    }
}

}  // namespace

TEST_CASE("every corpus Leap recording reads") {
    for (const auto& path : testutil::list_dir(testutil::data("corpus/leap"))) {
        CAPTURE(path);
        Take t = read_leap_recording(path);
        CHECK(t.frames.size() > 50);
        std::size_t hands = 0;
        for (auto& f : t.frames)
            for (auto& h : f.hands) {
                ++hands;
                for (int d = 0; d < 5; ++d)
                    for (int b = 0; b < 4; ++b) {
                        const Mat3& B = h.digits[d].bones[b].basis;
                        double det = determinant(B);
                        CHECK(std::fabs(std::fabs(det) - 1.0) < 1e-3);
                        CHECK((det < 0) == (h.type == HandType::Left));
                    }
            }
        CHECK(hands > 0);
        bool has_bases = path.find("pinch") != std::string::npos;
        CHECK(t.info.bases_reconstructed == !has_bases);
        CHECK(t.info.arm_estimated);  // no corpus recording has arm data
        // Every recording solves to finite angles for the hand it has.
        bool right = false;
        for (auto& f : t.frames)
            for (auto& h : f.hands) right |= h.type == HandType::Right;
        auto a = solve_angles_of(t, right ? HandType::Right : HandType::Left);
        CHECK(std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); }));
    }
}

TEST_CASE("pinch .json and .json.lz give the same take") {
    Take a = read_leap_recording(testutil::data(kPinch));
    Take b = read_leap_recording(testutil::data(kPinch + ".lz"));
    CHECK(a.frames.size() == 133);
    CHECK(a.info.declared_frames == 133);
    CHECK(a.info.format.find("formatVersion 2") != std::string::npos);
    CHECK(b.info.format.find(".json.lz") != std::string::npos);
    check_same_take(a, b);
}

TEST_CASE("formatVersion 0.1/1 recordings: bases reconstructed, fingers by type") {
    Take t = read_leap_recording(testutil::data("corpus/leap/HandSplay-110fps.json.lz"));
    bool said = false;
    for (auto& w : t.info.warnings) said |= w.find("reconstructed") != std::string::npos;
    CHECK(said);
    // Reconstructed bone z axes point from tip to base.
    for (auto& f : t.frames)
        for (auto& h : f.hands)
            for (int d = 0; d < 5; ++d)
                for (int b = 1; b < 4; ++b) {
                    const Bone& bone = h.digits[d].bones[b];
                    Vec3 u = bone.next_joint - bone.prev_joint;
                    if (norm(u) < 1e-6) continue;
                    CHECK(dot(bone.basis.col(2), normalized(u)) == doctest::Approx(-1.0).epsilon(1e-9));
                }
}

TEST_CASE("a JSON array and a JSON-lines stream of v6 frames read like the packed file") {
    auto frames = pinch_frames_unpacked();
    Take packed = read_leap_recording(testutil::data(kPinch));
    std::string dir = testutil::scratch_dir("leap-containers");
    json arr = frames;
    Take from_array = read_leap_recording(write_scratch(dir, "frames.json", arr.dump()));
    CHECK(from_array.info.format.find("array") != std::string::npos);
    check_same_take(packed, from_array);

    std::string lines = "{\"serviceVersion\":\"2.0.0+15368\",\"version\":6}\n";
    lines += "{\"event\":{\"type\":\"deviceEvent\",\"state\":{\"attached\":true,\"streaming\":true,\"id\":\"L1\"}}}\n";
    for (auto& f : frames) lines += f.dump() + "\n";
    Take from_lines = read_leap_recording(write_scratch(dir, "stream.jsonl", lines));
    CHECK(from_lines.info.format.find("lines") != std::string::npos);
    check_same_take(packed, from_lines);
}

TEST_CASE("hand ids that change, pointables in any order, frames with no hand") {
    auto frames = pinch_frames_unpacked();
    Take reference = read_leap_recording(testutil::data(kPinch));
    std::mt19937 rng(7);
    json out = json::array();
    for (std::size_t i = 0; i < frames.size(); ++i) {
        json f = frames[i];
        std::int64_t new_id = i < 60 ? 87 : 88;  // tracking lost and regained
        f["hands"][0]["id"] = new_id;
        for (auto& p : f["pointables"]) {
            p["handId"] = new_id;
            p["id"] = new_id * 10 + p["id"].get<std::int64_t>() % 10;
        }
        std::shuffle(f["pointables"].begin(), f["pointables"].end(), rng);
        out.push_back(f);
        if (i % 10 == 5) {  // an empty frame in between
            json empty = {{"id", 0},
                          {"timestamp", f["timestamp"].get<std::int64_t>() + 1},
                          {"hands", json::array()},
                          {"pointables", json::array()}};
            out.push_back(empty);
        }
    }
    std::string dir = testutil::scratch_dir("leap-quirks");
    Take t = read_leap_recording(write_scratch(dir, "quirks.json", out.dump()));
    CHECK(t.frames.size() > reference.frames.size());
    CHECK(max_diff(solve_angles_of(t), solve_angles_of(reference)) == 0.0);
}

TEST_CASE("two hands: the right hand wherever it is, a mirrored left hand gives the same angles") {
    auto frames = pinch_frames_unpacked();
    Take reference = read_leap_recording(testutil::data(kPinch));
    for (bool proper : {false, true}) {
        CAPTURE(proper);
        json two = json::array(), left_only = json::array();
        for (auto& f : frames) {
            json l = f;
            json& hand = l["hands"][0];
            hand["id"] = 5;
            std::vector<json*> pts;
            for (auto& p : l["pointables"]) {
                p["handId"] = 5;
                p["id"] = 50 + p["id"].get<std::int64_t>() % 10;
                pts.push_back(&p);
            }
            mirror_hand_json(hand, pts, proper);
            json both = f;
            both["hands"] = json::array({hand, f["hands"][0]});  // left first
            for (auto& p : l["pointables"]) both["pointables"].push_back(p);
            two.push_back(both);
            left_only.push_back(l);
        }
        std::string dir = testutil::scratch_dir("leap-two-hands");
        Take t2 = read_leap_recording(write_scratch(dir, "two.json", two.dump()));
        for (auto& fr : t2.frames) REQUIRE(fr.hands.size() == 2);
        // Left-hand bases arrive in the legacy convention whatever was written.
        CHECK(determinant(t2.frames[0].hands[0].digits[1].bones[1].basis) < 0);
        for (auto mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal}) {
            auto right = solve_angles_of(reference, HandType::Right, mode);
            CHECK(max_diff(solve_angles_of(t2, HandType::Right, mode), right) == 0.0);
            CHECK(max_diff(solve_angles_of(t2, HandType::Left, mode), right) < 1e-9);
        }
        SolveOptions o;
        o.hand = HandType::Left;
        SolveResult lr = solve(t2, o);
        CHECK(lr.skeleton.joints[2].name == "LeftHand");
        Take left = read_leap_recording(write_scratch(dir, "left.json", left_only.dump()));
        CHECK_THROWS_AS(solve(left, SolveOptions{}), InputError);  // no right hand anywhere
    }
}

TEST_CASE("frame-rate throttle keeps frames more than floor(1e6/f) us apart") {
    Take t = read_leap_recording(testutil::data(kPinch));
    for (double fps : {30.0, 20.0, 56.0}) {
        SolveOptions o;
        o.fps = fps;
        SolveResult r = solve(t, o);
        auto gap = static_cast<std::int64_t>(std::floor(1e6 / fps));
        std::vector<std::int64_t> expect{t.frames[0].timestamp_us};
        for (auto& f : t.frames)
            if (f.timestamp_us - expect.back() > gap) expect.push_back(f.timestamp_us);
        CHECK(r.track.timestamps_us == expect);
        CHECK(r.fps == fps);
    }
    SolveOptions ranged;
    ranged.range_first = 10;
    ranged.range_last = 20;
    SolveResult rr = solve(t, ranged);
    CHECK(rr.frames() == 11);
    CHECK(rr.track.timestamps_us.front() == t.frames[9].timestamp_us);
    CHECK(rr.times_s.front() == 0.0);
}

TEST_CASE("broken recordings give located errors") {
    std::string dir = testutil::scratch_dir("leap-broken");
    std::string text = read_file(testutil::data(kPinch));
    auto expect_error = [&](const std::string& name, const std::string& content, const std::string& needle) {
        std::string p = write_scratch(dir, name, content);
        try {
            read_leap_recording(p);
            FAIL("no error for " << name);
        } catch (const InputError& e) {
            std::string w = e.what();
            CAPTURE(w);
            CHECK(w.find(p) == 0);
            CHECK(w.find(needle) != std::string::npos);
        }
    };
    expect_error("truncated.json", text.substr(0, text.size() / 2), "invalid JSON");
    expect_error("empty.json", "", "empty");
    expect_error("junk.json", std::string("\x01\x02\xff\xfe{{", 6), "");
    expect_error("bad.lz", "!!!not base64!!!", "lz-string");
    expect_error("trunc.json.lz", lz_compress_base64(text).substr(0, 5000), "");
    expect_error("lines.jsonl", "{\"id\":1,\"timestamp\":5,\"hands\":[]}\n{\"id\":2,\n", ":2:");
    // Numbers that no integer field can hold (found by the fuzzer: the cast
    // to int64 was undefined behaviour): a located error.
    expect_error("huge-timestamp.jsonl",
                 "{\"timestamp\":1}\n{\"timestamp\":33333333333333333333333333333333333333333331}\n",
                 "timestamp is out of range");
    auto huge = pinch_frames_unpacked();
    huge[2]["id"] = 1e300;
    expect_error("huge-id.json", json(huge).dump(), "frame 3: id is out of range");
    huge = pinch_frames_unpacked();
    huge[1]["hands"][0]["id"] = -1e19;
    expect_error("huge-hand-id.json", json(huge).dump(), "id is out of range");
    // A frame whose hand has no palm normal: named by frame number.
    auto frames = pinch_frames_unpacked();
    frames[3]["hands"][0].erase("palmNormal");
    expect_error("nonormal.json", json(frames).dump(), "frame 4: missing palmNormal");
    // Four fingers only.
    frames = pinch_frames_unpacked();
    frames[0]["pointables"].erase(frames[0]["pointables"].begin());
    expect_error("fourfingers.json", json(frames).dump(), "4 fingers");
    // The bridge's bare `undefined` for more than two hands.
    expect_error("undefined.jsonl", "{\"id\":1,\"timestamp\":5,\"hands\":undefined}\n", "invalid JSON");
}
