// Opening any file the engine reads (formats/input.hpp): which reader the
// content or name picks, what comes back, and the errors for files no
// reader takes. The CLI's info/convert/render and the editor go through it.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/input.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <string>

using namespace rosemotion;

namespace {
const std::string kPinchLz = testutil::data("corpus/leap/pinch-57fps.json.lz");
const std::string kHello = testutil::data("corpus/bvh/odd_leapmotion_hello_world_frames_mismatch.bvh");

std::string write_scratch(const std::string& dir, const std::string& name, const std::string& bytes) {
    const std::string p = dir + "/" + name;
    write_file_atomic(p, bytes);
    return p;
}
}  // namespace

TEST_CASE("input: a Leap recording, a BVH by name or by content, and a take each reach their reader") {
    const std::string dir = testutil::scratch_dir("input-kinds");

    LoadedInput rec = load_input(kPinchLz);
    CHECK(rec.kind == InputKind::LeapRecording);
    REQUIRE(rec.take);
    CHECK_FALSE(rec.bvh);
    CHECK_FALSE(rec.take_file);
    CHECK(rec.path == kPinchLz);
    const Take direct = read_leap_recording(kPinchLz);
    CHECK(rec.take->frames.size() == direct.frames.size());
    CHECK(rec.take->frames.size() == 133);
    CHECK(rec.notes() == direct.info.warnings);

    // The BVH reader's warning about the frame count comes back as a note;
    // the same text under another name is found by its HIERARCHY line, also
    // after a UTF-8 BOM and blank lines.
    LoadedInput bvh = load_input(kHello);
    CHECK(bvh.kind == InputKind::Bvh);
    CHECK(bvh.is_bvh());
    REQUIRE(bvh.bvh);
    CHECK_FALSE(bvh.take);
    REQUIRE(bvh.notes().size() == 1);
    CHECK(bvh.notes()[0].find("frames_mismatch.bvh:108: ") != std::string::npos);
    const std::string text = read_file(kHello);
    const std::string renamed = write_scratch(dir, "hello.txt", "\xEF\xBB\xBF\r\n\n  " + text);
    LoadedInput sniffed = load_input(renamed);
    CHECK(sniffed.kind == InputKind::Bvh);
    REQUIRE(sniffed.bvh);
    CHECK(sniffed.bvh->motion.frames == bvh.bvh->motion.frames);
    CHECK(sniffed.bvh->motion.skeleton.joints.size() == bvh.bvh->motion.skeleton.joints.size());
    CHECK(sniff_input("HIERARCHY\nROOT x", "a.json") == InputKind::Bvh);
    CHECK(sniff_input("[{\"id\": 1}]", "motion.BVH") ==
          InputKind::Bvh);  // the name says so (the reader then refuses it)
    CHECK(sniff_input("[{\"id\": 1}]", "motion.json") == InputKind::LeapRecording);

    // A take written from the recording: metadata and recovery beside the frames.
    const std::string take_path = dir + "/pinch.take";
    {
        TakeMetadata m;
        m.source = "replay:" + kPinchLz;
        m.hand = "right";
        TakeWriter w(take_path, m);
        for (const Frame& f : direct.frames) w.append(f);
        TakeEnd e;
        e.stop_reason = "source ended";
        w.close(e);
    }
    LoadedInput take = load_input(take_path);
    CHECK(take.kind == InputKind::Take);
    REQUIRE(take.take);
    REQUIRE(take.take_file);
    CHECK(take.take->frames.size() == direct.frames.size());
    CHECK(take.take_file->take.frames.empty());  // moved, not copied
    CHECK(take.take_file->metadata.hand == "right");
    CHECK(take.take_file->recovery.closed);
    REQUIRE(take.take_file->end);
    CHECK(take.take_file->end->stop_reason == "source ended");
    // The replay source's reader takes the same path through the same rule.
    CHECK(read_take_or_recording(take_path).frames.size() == direct.frames.size());
    CHECK(read_take_or_recording(kPinchLz).frames.size() == direct.frames.size());
}

TEST_CASE("input: files no reader takes are InputErrors naming the file") {
    const std::string dir = testutil::scratch_dir("input-errors");
    auto message = [](auto&& f) -> std::string {
        try {
            f();
        } catch (const InputError& e) {
            return e.what();
        }
        return "no InputError";
    };
    const std::string missing = dir + "/missing.json";
    CHECK(message([&] { load_input(missing); }).find(missing) != std::string::npos);
    const std::string junk = write_scratch(dir, "junk.json", "this is not a recording\n");
    CHECK(message([&] { load_input(junk); }).find(junk) != std::string::npos);
    const std::string bad_bvh = write_scratch(dir, "bad.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
    const std::string m = message([&] { load_input(bad_bvh); });
    CHECK(m.find(bad_bvh + ":") == 0);  // located: file:line:column
    // A BVH is no frame source for replay.
    const std::string r = message([&] { read_take_or_recording(kHello); });
    CHECK(r.find(kHello) != std::string::npos);
    CHECK(r.find("BVH") != std::string::npos);
}
