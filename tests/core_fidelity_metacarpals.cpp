// Metacarpal bases estimated for recordings without carpal positions
// (issue 13 item 6, docs/skeleton.md 6.2): on every corpus recording without
// them the hand length and metacarpal lengths are those of an adult hand in
// Buchholz et al.'s (1992) proportions, the joint angles do not change, and
// every output says so; recordings with carpal positions give bit-equal
// outputs to those written before the estimate existed.
#include "test_util.hpp"

#include "edit/edit_file.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/angles.hpp"
#include "solve/metacarpals.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

using namespace rosemotion;

namespace {

// The solve `convert --to anybody` makes: the AnyBody horizontal reference,
// whose rest offsets keep the tracked lengths in the neutral posture's
// directions (docs/angles.md 4.3).
SolveResult anybody_solve(const Take& take) {
    SolveOptions o;
    o.reference = ReferenceMode::AnyBodyHorizontal;
    return solve(take, o);
}

// The values of FingerLength.any (name -> metres) of such a solve.
std::map<std::string, double> finger_lengths(const SolveResult& r) {
    InterpolationHeader h;
    h.source = "test";
    h.reference = "anybody-horizontal";
    std::map<std::string, double> out;
    for (const NamedText& f : format_interpolation_files(angles_of(r), r.skeleton, h)) {
        if (f.name != "FingerLength.any") continue;
        std::istringstream in(f.text);
        for (std::string line; std::getline(in, line);) {
            const auto eq = line.find(" = DesignVar(");
            if (eq != std::string::npos) out[line.substr(0, eq)] = std::stod(line.substr(eq + 13));
        }
    }
    return out;
}

// The take as the reader gave it before the estimate: every index..pinky
// metacarpal of zero length, from the knuckle.
Take with_zero_metacarpals(Take t) {
    t.info.carpals_estimated = false;
    for (Frame& fr : t.frames)
        for (Hand& h : fr.hands)
            for (int f = 1; f < 5; ++f) h.digits[f].bones[0].prev_joint = h.digits[f].bones[0].next_joint;
    return t;
}

const char* const kMcNames[4] = {"Finger2MCLength", "Finger3MCLength", "Finger4MCLength", "Finger5MCLength"};

}  // namespace

TEST_CASE("fidelity metacarpals: recordings without carpal positions get an adult hand's metacarpals") {
    for (const char* name : {"HandSplay-110fps.json.lz", "grab.json.lz", "wave.json.lz"}) {
        CAPTURE(name);
        const Take take = read_leap_recording(testutil::data(std::string("corpus/leap/") + name));
        REQUIRE(take.info.carpals_estimated);
        bool warned = false;
        for (const std::string& w : take.info.warnings) warned = warned || w == kCarpalsEstimatedNote;
        CHECK(warned);
        const SolveResult r = anybody_solve(take);
        const auto len = finger_lengths(r);
        const double predicted = hand_length_from_phalanges(take.frames.front().hands.front()) / 1000;
        std::printf(
            "%s: hand length predicted from the phalanges %.4f m, FingerLength.any HandLength %.4f m, "
            "Finger2..5MCLength %.4f %.4f %.4f %.4f m (before the estimate: HandLength %.4f m, MC 0)\n",
            name, predicted, len.at("HandLength"), len.at(kMcNames[0]), len.at(kMcNames[1]), len.at(kMcNames[2]),
            len.at(kMcNames[3]), finger_lengths(anybody_solve(with_zero_metacarpals(take))).at("HandLength"));
        // An adult hand: Buchholz et al.'s subjects, and Leap's own model in
        // pinch-57fps (0.166 m), lie in 0.15..0.22 m.
        CHECK(predicted > 0.15);
        CHECK(predicted < 0.22);
        for (int f = 0; f < 4; ++f) {
            // Each metacarpal is its ratio of the predicted hand length, and
            // between 4 and 8 cm.
            CHECK(len.at(kMcNames[f]) == doctest::Approx(kBuchholzRatios[f + 1][0] * predicted).epsilon(0.01));
            CHECK(len.at(kMcNames[f]) > 0.04);
            CHECK(len.at(kMcNames[f]) < 0.08);
        }
        // HandLength runs from the mean of the metacarpal bases (the wrist
        // estimate, a little distal of the wrist crease) to the middle tip.
        CHECK(len.at("HandLength") > 0.85 * predicted);
        CHECK(len.at("HandLength") < predicted);

        // The bases sit in the palm at every frame: 4..8 cm behind the
        // knuckles, the same length in every frame (the phalanges are rigid
        // in the tracker's model), bases spread less than the knuckles.
        double worst_change = 0;
        const Hand& first = take.frames.front().hands.front();
        for (const Frame& fr : take.frames)
            for (const Hand& h : fr.hands)
                for (int f = 1; f < 5; ++f) {
                    const Bone& mc = h.digits[f].bones[0];
                    const Bone& mc0 = first.digits[f].bones[0];
                    worst_change = std::max(worst_change, std::fabs(norm(mc.next_joint - mc.prev_joint) -
                                                                    norm(mc0.next_joint - mc0.prev_joint)));
                    CHECK(dot(mc.next_joint - mc.prev_joint, h.palm.direction) > 40);
                }
        const double knuckles = norm(first.digits[1].bones[0].next_joint - first.digits[4].bones[0].next_joint);
        const double bases = norm(first.digits[1].bones[0].prev_joint - first.digits[4].bones[0].prev_joint);
        std::printf(
            "%s: metacarpal length changes by at most %.4f mm over the frames; bases spread %.1f mm, "
            "knuckles %.1f mm\n",
            name, worst_change, bases, knuckles);
        CHECK(worst_change < 0.5);
        CHECK(bases < 0.7 * knuckles);

        // The joint angles do not depend on the estimate: bit-equal to the
        // zero-length metacarpals of before, in both reference modes.
        const Take zero = with_zero_metacarpals(take);
        for (ReferenceMode mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal}) {
            SolveOptions o;
            o.reference = mode;
            const SolveResult now = solve(take, o), before = solve(zero, o);
            REQUIRE(before.angles_deg.size() == now.angles_deg.size());
            std::size_t differ = 0;
            for (std::size_t i = 0; i < now.angles_deg.size(); ++i) differ += now.angles_deg[i] != before.angles_deg[i];
            CHECK(differ == 0);
        }
    }
}

TEST_CASE("fidelity metacarpals: on pinch-57fps the estimate is near the tracker's own carpal positions") {
    const Take take = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    REQUIRE_FALSE(take.info.carpals_estimated);
    Take stripped = with_zero_metacarpals(take);
    stripped.info.carpals_estimated = true;
    double worst = 0, sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < take.frames.size(); ++i)
        for (std::size_t k = 0; k < take.frames[i].hands.size(); ++k) {
            Hand& h = stripped.frames[i].hands[k];
            REQUIRE(estimate_carpal_bases(h));
            for (int f = 1; f < 5; ++f) {
                const double d =
                    norm(h.digits[f].bones[0].prev_joint - take.frames[i].hands[k].digits[f].bones[0].prev_joint);
                worst = std::max(worst, d);
                sum += d;
                ++n;
            }
        }
    const auto recorded = finger_lengths(anybody_solve(take));
    const auto estimated = finger_lengths(anybody_solve(stripped));
    std::printf(
        "pinch-57fps, carpal positions stripped and estimated: bases %.1f mm from the recorded ones on "
        "average, %.1f mm at worst; HandLength %.4f m (recorded %.4f m); MC %.4f %.4f %.4f %.4f m (recorded "
        "%.4f %.4f %.4f %.4f m)\n",
        sum / n, worst, estimated.at("HandLength"), recorded.at("HandLength"), estimated.at(kMcNames[0]),
        estimated.at(kMcNames[1]), estimated.at(kMcNames[2]), estimated.at(kMcNames[3]), recorded.at(kMcNames[0]),
        recorded.at(kMcNames[1]), recorded.at(kMcNames[2]), recorded.at(kMcNames[3]));
    // Leap's model places its carpal points further back than the CMC joint
    // centres of Buchholz et al.; within 15 mm and 10 % of its hand length.
    CHECK(worst < 15);
    CHECK(estimated.at("HandLength") == doctest::Approx(recorded.at("HandLength")).epsilon(0.10));
}

TEST_CASE("fidelity metacarpals: recordings with carpal positions give bit-equal outputs, others say so") {
    // XXH64 of the outputs written by the commit before the estimate (3c0b6a5),
    // tests/data/golden/pinch-57fps.outputs.xxh64; AnyBody files without their
    // "// Written by" line (it names the version and the input's path).
    std::map<std::string, std::string> golden;
    {
        std::ifstream in(testutil::data("golden/pinch-57fps.outputs.xxh64"));
        for (std::string hash, file; in >> hash >> file;) golden[file] = hash;
    }
    REQUIRE(golden.size() >= 10);
    const std::string dir = testutil::scratch_dir("mc-golden");
    const std::string x = testutil::exe();
    auto hash_of = [](const std::string& path) {
        std::string text = read_file(path), kept;
        std::istringstream in(text);
        if (path.size() > 4 && path.substr(path.size() - 4) == ".any") {
            for (std::string line; std::getline(in, line);)
                if (line.rfind("// Written by", 0) != 0) kept += line + "\n";
            text = kept;
        }
        char buf[20];
        std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(xxh64(text.data(), text.size())));
        return std::string(buf);
    };
    int compared = 0;
    for (const std::string in : {"pinch-57fps.json", "pinch-57fps.json.lz"}) {
        const std::string src = testutil::data("corpus/leap/" + in);
        const std::string o = dir + "/" + in;
        REQUIRE(testutil::run({x, "convert", src, o + ".rot.bvh"}).exit_code == 0);
        REQUIRE(testutil::run({x, "convert", src, o + ".pos.bvh", "--channels", "position"}).exit_code == 0);
        REQUIRE(testutil::run({x, "convert", src, o + ".csv"}).exit_code == 0);
        REQUIRE(testutil::run({x, "convert", src, o + ".trc"}).exit_code == 0);
        REQUIRE(testutil::run({x, "convert", src, o + ".mot"}).exit_code == 0);
        REQUIRE(testutil::run({x, "convert", src, o + ".any", "--to", "anybody"}).exit_code == 0);
        std::vector<std::string> files = {in + ".rot.bvh", in + ".pos.bvh", in + ".csv", in + ".trc", in + ".mot"};
        for (const char* any :
             {"Elbow", "Finger1", "Finger2", "Finger3", "Finger4", "Finger5", "FingerLength", "TimeSeries", "Wrist"})
            files.push_back(in + ".any/" + any + ".any");
        for (const std::string& f : files) {
            CAPTURE(f);
            REQUIRE(golden.count(f) == 1);
            CHECK(hash_of(dir + "/" + f) == golden.at(f));
            ++compared;
        }
        const auto info = testutil::run({x, "info", src});
        CHECK(info.out.find("metacarpals: from the recording") != std::string::npos);
    }
    std::printf("pinch-57fps (.json and .json.lz): %d outputs compared with those written before the estimate\n",
                compared);

    // Without carpal positions: info, CSV, AnyBody, glTF and .mot say so.
    const std::string grab = testutil::data("corpus/leap/grab.json.lz");
    const auto info = testutil::run({x, "info", grab});
    CHECK(info.out.find("metacarpals: estimated") != std::string::npos);
    REQUIRE(testutil::run({x, "convert", grab, dir + "/grab.csv"}).exit_code == 0);
    REQUIRE(testutil::run({x, "convert", grab, dir + "/grab.mot"}).exit_code == 0);
    REQUIRE(testutil::run({x, "convert", grab, dir + "/grab.gltf"}).exit_code == 0);
    REQUIRE(testutil::run({x, "convert", grab, dir + "/grab.any", "--to", "anybody"}).exit_code == 0);
    CHECK(read_file(dir + "/grab.csv").rfind(std::string("# ") + kCarpalsEstimatedNote + "\n", 0) == 0);
    CHECK(read_file(dir + "/grab.mot").find("metacarpal bases estimated") != std::string::npos);
    CHECK(read_file(dir + "/grab.gltf").find("Buchholz") != std::string::npos);
    for (const char* any : {"Finger2.any", "Wrist.any", "FingerLength.any"})
        CHECK(read_file(dir + "/grab.any/" + any).find("Buchholz") != std::string::npos);
}

TEST_CASE("fidelity metacarpals: a take saved from such a recording keeps saying its bases are estimated") {
    // The metadata (the editor's "save in/out as take") or the hand records
    // (a take recorded from a replay or a live stream: the reader marks each
    // hand it estimated) say so; either is enough.
    const Take grab = read_leap_recording(testutil::data("corpus/leap/grab.json.lz"));
    for (const Frame& f : grab.frames)
        for (const Hand& h : f.hands) REQUIRE(h.carpals_estimated);
    const std::string dir = testutil::scratch_dir("mc-take");
    for (bool in_meta : {true, false})
        for (bool in_records : {true, false}) {
            const bool estimated = in_meta || in_records;
            const std::string path = dir + "/" + (in_meta ? "m" : "") + (in_records ? "r" : "") + ".take";
            {
                TakeMetadata meta;
                meta.source = "test";
                meta.carpals_estimated = in_meta;
                TakeWriter w(path, meta);
                for (Frame f : grab.frames) {
                    for (Hand& h : f.hands) h.carpals_estimated = in_records;
                    w.append(f);
                }
                w.close(TakeEnd{"test", 0, 0, static_cast<std::int64_t>(grab.frames.size()), 0, 0, ""});
            }
            CAPTURE(path);
            const Take back = read_take_file(path).take;
            CHECK(back.info.carpals_estimated == estimated);
            int warned = 0;
            for (const std::string& w : back.info.warnings) warned += w == kCarpalsEstimatedNote;
            CHECK(warned == (estimated ? 1 : 0));  // once, whoever says it
            const auto store = read_frame_store(path);
            CHECK(store->info().carpals_estimated == estimated);
            CHECK(angles_of(solve(back, SolveOptions{})).carpals_estimated == estimated);
        }
}
