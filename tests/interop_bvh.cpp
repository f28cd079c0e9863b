// Interoperability of the BVH files we write (docs/bvh.md 5):
// every file must load in two independent readers — three.js's BVHLoader
// (node, tests/js/bvh_positions.mjs) and assimp (the library, and the
// `assimp info` CLI) — without errors or warnings, with the same node count
// and hierarchy, and give the same joint world positions as our
// forward_kinematics at sampled frames (first, last and 5 in between).
//
// Where a reader reads position channels differently from our FK (docs/bvh.md
// 5.2: three.js adds the values to OFFSET, assimp ignores position channels
// unless a joint has exactly 6 channels; our FK replaces), the affected
// joints are not skipped: they are compared with our FK of the motion as that
// reader interprets it, and the test reports how many joints that concerns
// and how far the reader is from our own reading. Files written from a solve
// must not be affected at all.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/leap/leap_recording.hpp"
#include "model/motion.hpp"
#include "solve/solver.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifdef ROSEMOTION_HAVE_ASSIMP
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#endif

using namespace rosemotion;
namespace fs = std::filesystem;

namespace {

constexpr double kReaderTol = 1e-3;  // file units (mm for our files)
constexpr double kTrackTol = 0.01;   // mm

std::string fmt(double x, int prec = 6) {
    char b[64];
    std::snprintf(b, sizeof b, "%.*g", prec, x);
    return b;
}
std::string fmt(Vec3 v) { return "(" + fmt(v.x, 9) + ", " + fmt(v.y, 9) + ", " + fmt(v.z, 9) + ")"; }

// ---- the layout of a written file -----------------------------------------------

/// One node of a written BVH file, in declaration (depth-first) order.
struct FileNode {
    int joint = -1;   ///< our joint whose FK position this node has
    int parent = -1;  ///< index into the layout
    bool end_site = false;
    bool added = false;  ///< End Site the writer adds under a leaf JOINT (OFFSET 0)
    std::string name;    ///< name written (end sites: our name for them)
};

/// What format_bvh writes: joints depth first, children in index order, an
/// End Site with OFFSET 0 under every leaf JOINT that has none (bvh.hpp).
std::vector<FileNode> file_layout(const Skeleton& sk) {
    const std::vector<std::string> names = bvh_output_names(sk);
    const int n = static_cast<int>(sk.joints.size());
    std::vector<std::vector<int>> children(static_cast<std::size_t>(n));
    int root = -1;
    for (int i = 0; i < n; ++i) {
        const int p = sk.joints[static_cast<std::size_t>(i)].parent;
        if (p < 0)
            root = i;
        else
            children[static_cast<std::size_t>(p)].push_back(i);
    }
    std::vector<FileNode> out;
    auto visit = [&](auto&& self, int j, int parent_node) -> void {
        const Joint& jt = sk.joints[static_cast<std::size_t>(j)];
        const int me = static_cast<int>(out.size());
        out.push_back({j, parent_node, jt.end_site, false, names[static_cast<std::size_t>(j)]});
        const auto& ch = children[static_cast<std::size_t>(j)];
        if (!jt.end_site && ch.empty()) out.push_back({j, me, true, true, names[static_cast<std::size_t>(j)] + "_Nub"});
        for (int c : ch) self(self, c, me);
    };
    REQUIRE(root >= 0);
    visit(visit, root, -1);
    return out;
}

std::vector<int> sample_frames(int frames) {
    std::set<int> s;
    for (int i = 0; i <= 6; ++i) s.insert(static_cast<int>(std::lround(i * (frames - 1) / 6.0)));
    return {s.begin(), s.end()};
}

/// World positions [node][sample] of a motion's FK mapped onto the layout.
std::vector<std::vector<Vec3>> fk_positions(const Motion& m, const std::vector<FileNode>& layout,
                                            const std::vector<int>& frames) {
    std::vector<std::vector<Vec3>> out(layout.size());
    std::vector<JointPose> poses;
    for (int f : frames) {
        forward_kinematics(m, f, poses);
        for (std::size_t i = 0; i < layout.size(); ++i)
            out[i].push_back(poses[static_cast<std::size_t>(layout[i].joint)].position);
    }
    return out;
}

// ---- how each reader interprets position channels (docs/bvh.md 5.2) ------------------

enum class Reader { Three, Assimp };
const char* to_string(Reader r) { return r == Reader::Three ? "three.js" : "assimp"; }

/// The motion as `reader` reads it, expressed for our FK (which replaces
/// OFFSET components by position channel values): three.js uses OFFSET +
/// value; assimp ignores position channels of a joint unless it has exactly
/// 6 channels. `differs[j]` is set for joints whose own values changed, and
/// `affected[j]` for those whose world position may differ (self or ancestor).
Motion as_read_by(const Motion& m, Reader reader, std::vector<bool>& differs, std::vector<bool>& affected) {
    Motion v = m;
    const auto& joints = m.skeleton.joints;
    differs.assign(joints.size(), false);
    affected.assign(joints.size(), false);
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Joint& jt = joints[j];
        for (std::size_t c = 0; c < jt.channels.size(); ++c) {
            const Channel ch = jt.channels[c];
            if (is_rotation(ch)) continue;
            const double off = jt.offset[channel_axis(ch)];
            for (int f = 0; f < m.frames; ++f) {
                double& x = v.frame(f)[jt.first_channel + static_cast<int>(c)];
                const double was = x;
                if (reader == Reader::Three)
                    x = off + x;
                else if (jt.channels.size() != 6)
                    x = off;
                if (x != was) differs[j] = true;
            }
        }
        affected[j] = differs[j] || (jt.parent >= 0 && affected[static_cast<std::size_t>(jt.parent)]);
    }
    return v;
}

// ---- reader output -------------------------------------------------------------------

struct ReaderNode {
    std::string name;
    int parent = -1;
    bool end_site = false;
    std::vector<Vec3> pos;  ///< per sampled frame
};
struct ReaderResult {
    std::string error;  ///< non-empty: the reader failed or complained
    std::vector<ReaderNode> nodes;
    int frames = 0;
    double frame_time = 0;
    std::string version;
};

std::string js_dir() { return std::string(ROSEMOTION_TEST_SOURCE) + "/js"; }

/// Empty when node and the pinned three.js are usable, else what to do.
std::string three_unavailable() {
    const std::string pkg = js_dir() + "/node_modules/three/package.json";
    if (!fs::exists(pkg))
        return js_dir() + "/node_modules/three is missing: run scripts/setup.sh (it runs `npm ci` in tests/js)";
    auto r = testutil::run({"node", "--version"});
    if (r.exit_code != 0)
        return "`node` is not on PATH (exit " + std::to_string(r.exit_code) + "): run scripts/setup.sh";
    std::ifstream want_in(js_dir() + "/package.json"), have_in(pkg);
    const auto want = nlohmann::json::parse(want_in)["dependencies"]["three"].get<std::string>();
    const auto have = nlohmann::json::parse(have_in)["version"].get<std::string>();
    if (want != have)
        return "tests/js/node_modules has three " + have + ", package.json pins " + want +
               ": run `npm ci` in tests/js (scripts/setup.sh does it for a fresh tree)";
    return {};
}

ReaderResult read_with_three(const std::string& path, const std::vector<int>& frames) {
    ReaderResult res;
    std::vector<std::string> argv = {"node", js_dir() + "/bvh_positions.mjs", path};
    for (int f : frames) argv.push_back(std::to_string(f));
    auto r = testutil::run(argv);
    if (r.exit_code != 0 || !r.err.empty()) {
        res.error = "node bvh_positions.mjs exit " + std::to_string(r.exit_code) + ": " + r.err;
        return res;
    }
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(r.out);
    } catch (const std::exception& e) {
        res.error = std::string("bad JSON from bvh_positions.mjs: ") + e.what();
        return res;
    }
    res.version = j["three"].get<std::string>();
    res.frames = j["frames"].get<int>();
    res.frame_time = j["frameTime"].get<double>();
    for (const auto& b : j["bones"]) {
        ReaderNode n;
        n.name = b["name"].get<std::string>();
        n.parent = b["parent"].get<int>();
        n.end_site = b["endSite"].get<bool>();
        for (const auto& p : b["positions"])
            n.pos.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
        res.nodes.push_back(std::move(n));
    }
    return res;
}

#ifdef ROSEMOTION_HAVE_ASSIMP
class CaptureStream : public Assimp::LogStream {
public:
    explicit CaptureStream(std::vector<std::string>* sink) : sink_(sink) {}
    void write(const char* message) override { sink_->push_back(message); }

private:
    std::vector<std::string>* sink_;
};

Mat3 to_mat3(const aiQuaternion& q) {
    // assimp's own conversion, evaluated in double from its float key.
    const aiQuaterniont<double> qd(q.w, q.x, q.y, q.z);
    const aiMatrix3x3t<double> r = qd.GetMatrix();
    return Mat3{{{r.a1, r.a2, r.a3}, {r.b1, r.b2, r.b3}, {r.c1, r.c2, r.c3}}};
}

/// Imports with the assimp library and composes each node's key of frame k
/// (position key k, or the single default key; rotation key k) down the
/// hierarchy; nodes without a channel (end sites) use mTransformation.
/// Warnings and errors from assimp's logger count as failure.
ReaderResult read_with_assimp(const std::string& path, const std::vector<int>& frames) {
    ReaderResult res;
    std::vector<std::string> log;
    Assimp::DefaultLogger::create(nullptr, Assimp::Logger::VERBOSE, 0);
    Assimp::DefaultLogger::get()->attachStream(new CaptureStream(&log), Assimp::Logger::Warn | Assimp::Logger::Err);
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(path, aiProcess_ValidateDataStructure);
    Assimp::DefaultLogger::kill();
    std::ostringstream problems;
    if (!scene) problems << "import failed: " << importer.GetErrorString() << "\n";
    for (const auto& l : log) problems << "assimp log: " << l << "\n";
    if (scene && scene->mNumAnimations != 1) problems << "expected 1 animation, got " << scene->mNumAnimations << "\n";
    res.error = problems.str();
    if (!res.error.empty()) return res;

    const aiAnimation* anim = scene->mAnimations[0];
    res.frames = static_cast<int>(anim->mDuration) + 1;
    res.frame_time = anim->mTicksPerSecond > 0 ? 1.0 / anim->mTicksPerSecond : 0;
    res.version = "lib";
    std::map<std::string, const aiNodeAnim*> channels;
    for (unsigned c = 0; c < anim->mNumChannels; ++c) {
        const aiNodeAnim* ch = anim->mChannels[c];
        if (!channels.emplace(ch->mNodeName.C_Str(), ch).second)
            problems << "two channels for node " << ch->mNodeName.C_Str() << "\n";
    }
    std::vector<const aiNode*> nodes;
    auto collect = [&](auto&& self, const aiNode* node, int parent) -> void {
        const int me = static_cast<int>(nodes.size());
        nodes.push_back(node);
        ReaderNode rn;
        rn.name = node->mName.C_Str();
        rn.parent = parent;
        rn.end_site = channels.find(rn.name) == channels.end();
        res.nodes.push_back(rn);
        for (unsigned i = 0; i < node->mNumChildren; ++i) self(self, node->mChildren[i], me);
    };
    collect(collect, scene->mRootNode, -1);

    // Key layout: ticks = frame index (docs/bvh.md 5.3 timing model).
    for (const auto& [name, ch] : channels) {
        if (ch->mNumRotationKeys != static_cast<unsigned>(res.frames))
            problems << name << ": " << ch->mNumRotationKeys << " rotation keys for " << res.frames << " frames\n";
        if (ch->mNumPositionKeys != 1 && ch->mNumPositionKeys != static_cast<unsigned>(res.frames))
            problems << name << ": " << ch->mNumPositionKeys << " position keys\n";
        for (unsigned k = 0; k < ch->mNumRotationKeys; ++k)
            if (ch->mRotationKeys[k].mTime != k) {
                problems << name << ": rotation key " << k << " at tick " << ch->mRotationKeys[k].mTime << "\n";
                break;
            }
        if (ch->mNumPositionKeys > 1)
            for (unsigned k = 0; k < ch->mNumPositionKeys; ++k)
                if (ch->mPositionKeys[k].mTime != k) {
                    problems << name << ": position key " << k << " at tick " << ch->mPositionKeys[k].mTime << "\n";
                    break;
                }
    }
    for (int k : frames)
        if (k >= res.frames) problems << "frame " << k << " requested, assimp has " << res.frames << "\n";
    res.error = problems.str();
    if (!res.error.empty()) return res;

    std::vector<JointPose> world(nodes.size());
    for (int k : frames) {
        for (std::size_t i = 0; i < nodes.size(); ++i) {
            const aiNode* node = nodes[i];
            Vec3 t;
            Mat3 r;
            auto it = channels.find(res.nodes[i].name);
            if (it != channels.end()) {
                const aiNodeAnim* ch = it->second;
                const aiVector3D p = ch->mPositionKeys[ch->mNumPositionKeys == 1 ? 0 : k].mValue;
                t = {p.x, p.y, p.z};
                r = to_mat3(ch->mRotationKeys[k].mValue);
            } else {
                const aiMatrix4x4& m = node->mTransformation;
                r = Mat3{{{m.a1, m.a2, m.a3}, {m.b1, m.b2, m.b3}, {m.c1, m.c2, m.c3}}};
                t = {m.a4, m.b4, m.c4};
            }
            const int p = res.nodes[i].parent;
            if (p < 0) {
                world[i] = {r, t};
            } else {
                const JointPose& pw = world[static_cast<std::size_t>(p)];
                world[i] = {pw.rotation * r, pw.position + pw.rotation * t};
            }
            res.nodes[i].pos.push_back(world[i].position);
        }
    }
    return res;
}
#endif

// ---- the comparison ----------------------------------------------------------------

struct FileReport {
    std::string label;
    int nodes = 0;
    int added_end_sites = 0;
    double max_diff[2] = {0, 0};            ///< |reader - expected| per reader
    int affected[2] = {0, 0};               ///< nodes the reader reads differently from our FK
    double max_vs_ours[2] = {0, 0};         ///< |reader - our FK| over those nodes
    std::vector<std::string> differing[2];  ///< joints whose own values a reader reads differently
    std::string differing_text[2];          ///< the same with their OFFSETs
};

/// Loads `path` (written from `m`) with `reader` and compares every node at
/// the sampled frames. `must_agree`: the reader must read every joint as our
/// FK does (no docs/bvh.md 5.2 divergence allowed).
void check_reader(Reader reader, const Motion& m, const std::string& path, const std::vector<FileNode>& layout,
                  const std::vector<int>& frames, bool must_agree, FileReport& rep) {
    const int ri = reader == Reader::Three ? 0 : 1;
    INFO("file: " << path << " (" << rep.label << "), reader: " << std::string(to_string(reader)));
    std::vector<bool> differs, affected;
    const Motion as_read = as_read_by(m, reader, differs, affected);
    const auto expected = fk_positions(as_read, layout, frames);
    const auto ours = fk_positions(m, layout, frames);
    for (std::size_t j = 0; j < differs.size(); ++j)
        if (differs[j]) {
            const Joint& jt = m.skeleton.joints[j];
            rep.differing[ri].push_back(jt.name);
            rep.differing_text[ri] +=
                (rep.differing_text[ri].empty() ? "" : ", ") + jt.name + " OFFSET " + fmt(jt.offset);
        }
    if (must_agree) {
        INFO("joints whose position channels this reader reads differently: " << rep.differing_text[ri]);
        CHECK(rep.differing[ri].empty());
    }

    ReaderResult rr;
    if (reader == Reader::Three) {
        rr = read_with_three(path, frames);
    } else {
#ifdef ROSEMOTION_HAVE_ASSIMP
        rr = read_with_assimp(path, frames);
#else
        FAIL("test_interop was built without libassimp-dev: run scripts/setup.sh, then reconfigure the build");
#endif
    }
    INFO("reader output: " << rr.error);
    // Not REQUIRE: the other reader and the CLI still run for this file.
    CHECK(rr.error.empty());
    if (!rr.error.empty()) return;
    CHECK(rr.frames == m.frames);
    CHECK(std::abs(rr.frame_time - m.frame_time_s) <= 1e-6 * m.frame_time_s);
    CHECK(rr.nodes.size() == layout.size());
    if (rr.nodes.size() != layout.size()) return;

    std::vector<std::string> mismatches;
    int shape_errors = 0;
    for (std::size_t i = 0; i < layout.size(); ++i) {
        const FileNode& fn = layout[i];
        const ReaderNode& rn = rr.nodes[i];
        std::string want_name = fn.name;
        if (fn.end_site)
            want_name =
                reader == Reader::Three ? "ENDSITE" : "EndSite_" + layout[static_cast<std::size_t>(fn.parent)].name;
        if (rn.name != want_name || rn.parent != fn.parent || rn.end_site != fn.end_site) {
            if (++shape_errors <= 10)
                mismatches.push_back("node " + std::to_string(i) + ": reader has \"" + rn.name + "\" parent " +
                                     std::to_string(rn.parent) + (rn.end_site ? " (end site)" : "") + ", we wrote \"" +
                                     want_name + "\" parent " + std::to_string(fn.parent) +
                                     (fn.end_site ? " (end site)" : ""));
            continue;
        }
        REQUIRE(rn.pos.size() == frames.size());
        const bool aff = affected[static_cast<std::size_t>(fn.joint)];
        if (aff) ++rep.affected[ri];
        for (std::size_t s = 0; s < frames.size(); ++s) {
            const double d = norm(rn.pos[s] - expected[i][s]);
            rep.max_diff[ri] = std::max(rep.max_diff[ri], d);
            if (aff) rep.max_vs_ours[ri] = std::max(rep.max_vs_ours[ri], norm(rn.pos[s] - ours[i][s]));
            if (!(d <= kReaderTol) && mismatches.size() < 20)
                mismatches.push_back("node " + rn.name + " (#" + std::to_string(i) + "), frame " +
                                     std::to_string(frames[s]) + ": " + to_string(reader) + " " + fmt(rn.pos[s]) +
                                     ", our FK" + (aff ? " of the motion as this reader reads it " : " ") +
                                     fmt(expected[i][s]) + ", |diff| " + fmt(d));
        }
    }
    std::string all;
    for (const auto& s : mismatches) all += "\n  " + s;
    INFO("disagreements:" << all);
    CHECK(shape_errors == 0);
    CHECK(mismatches.empty());
    CHECK(rep.max_diff[ri] <= kReaderTol);
}

/// Output without the CLI's progress lines ("51.5152 %").
std::string without_progress(const std::string& text) {
    std::istringstream in(text);
    std::string line, out;
    while (std::getline(in, line)) {
        const bool progress =
            !line.empty() && line.back() == '%' && line.find_first_not_of("0123456789. %") == std::string::npos;
        if (!progress) out += line + "\n";
    }
    return out;
}

/// `assimp info FILE`: exit 0, no ERROR / warning, node and channel counts.
void check_assimp_cli(const std::string& path, const std::vector<FileNode>& layout) {
    auto r = testutil::run({"assimp", "info", path});
    INFO("assimp info " << path << ": exit " << r.exit_code << "\nstdout:\n"
                        << without_progress(r.out) << "stderr:\n"
                        << r.err);
    REQUIRE_MESSAGE(r.exit_code != 127, "the `assimp` CLI is not on PATH: run scripts/setup.sh (assimp-utils)");
    const std::string all = r.out + r.err;
    CHECK(all.find("ERROR") == std::string::npos);
    CHECK(all.find("Warn") == std::string::npos);
    CHECK(all.find("WARN") == std::string::npos);
    CHECK(r.exit_code == 0);
    if (r.exit_code != 0) return;
    auto count_after = [&](const std::string& key) {
        auto pos = r.out.find("\n" + key);
        if (pos == std::string::npos) return -1;
        return std::atoi(r.out.c_str() + pos + 1 + key.size());
    };
    const int joints =
        static_cast<int>(std::count_if(layout.begin(), layout.end(), [](const FileNode& n) { return !n.end_site; }));
    CHECK(count_after("Nodes:") == static_cast<int>(layout.size()));
    CHECK(count_after("Animation Channels:") == joints);
    CHECK(count_after("Animations:") == 1);
}

void report(const FileReport& rep) {
    std::ostringstream s;
    s << rep.label << ": " << rep.nodes << " nodes (" << rep.added_end_sites << " End Sites added by the writer)";
    for (int ri = 0; ri < 2; ++ri) {
        s << "; " << (ri == 0 ? "three.js" : "assimp") << " max |diff| " << fmt(rep.max_diff[ri], 3);
        if (rep.affected[ri] > 0)
            s << " (" << rep.affected[ri] << " nodes compared with the reader's reading of position channels, "
              << "at most " << fmt(rep.max_vs_ours[ri], 6)
              << " from our FK; differing joints: " << rep.differing_text[ri] << ")";
    }
    MESSAGE(s.str());
}

void require_readers() {
    const std::string why = three_unavailable();
    REQUIRE_MESSAGE(why.empty(), why);
#ifndef ROSEMOTION_HAVE_ASSIMP
    FAIL("test_interop was built without libassimp-dev: run scripts/setup.sh, then reconfigure the build");
#endif
}

/// Writes `m` to `path` and checks both readers and (unless `cli` is false)
/// the assimp CLI.
FileReport check_written_file(const std::string& label, const Motion& m, const std::string& path, bool must_agree,
                              bool cli = true) {
    write_bvh(path, m);
    FileReport rep;
    rep.label = label;
    const auto layout = file_layout(m.skeleton);
    rep.nodes = static_cast<int>(layout.size());
    rep.added_end_sites =
        static_cast<int>(std::count_if(layout.begin(), layout.end(), [](const FileNode& n) { return n.added; }));
    const auto frames = sample_frames(m.frames);
    REQUIRE(frames.size() >= 2);
    check_reader(Reader::Three, m, path, layout, frames, must_agree, rep);
    // assimp replaces OFFSET by position channels for 6-channel joints as our
    // FK does; none of the files here has a 3-position-channel joint.
    check_reader(Reader::Assimp, m, path, layout, frames, true, rep);
    if (cli) check_assimp_cli(path, layout);
    report(rep);
    return rep;
}

/// Position-mode motions reproduce the tracked Leap joint positions.
void check_track_positions(const SolveResult& r, const Motion& m, const std::string& label) {
    INFO(label);
    REQUIRE(r.skeleton.joints.size() == static_cast<std::size_t>(kHandNodes));
    std::array<int, kHandNodes> idx{};
    int ends = 0;
    for (int n = 0; n < kHandNodes; ++n) {
        const std::string& name = r.skeleton.joints[static_cast<std::size_t>(n)].name;
        idx[n] = m.skeleton.find(name);
        INFO("node " << n << " " << name);
        REQUIRE(idx[n] >= 0);
        if (hand_node_is_end(n)) {
            const int e = m.skeleton.find(name + "_End");
            REQUIRE(e >= 0);
            CHECK(m.skeleton.joints[static_cast<std::size_t>(e)].end_site);
            CHECK(m.skeleton.joints[static_cast<std::size_t>(e)].parent == idx[n]);
            ++ends;
        }
    }
    CHECK(ends == 5);
    CHECK(m.skeleton.joints.size() == static_cast<std::size_t>(kHandNodes + 5));
    REQUIRE(r.track.frames() == m.frames);
    double worst = 0;
    std::string where;
    std::vector<JointPose> poses;
    for (int f = 0; f < m.frames; ++f) {
        forward_kinematics(m, f, poses);
        for (int n = 0; n < kHandNodes; ++n) {
            const Vec3 want = r.track.positions[static_cast<std::size_t>(f)][static_cast<std::size_t>(n)];
            const Vec3 got = poses[static_cast<std::size_t>(idx[n])].position;
            const double d = norm(got - want);
            if (d > worst) {
                worst = d;
                where = r.skeleton.joints[static_cast<std::size_t>(n)].name + " frame " + std::to_string(f) + ": FK " +
                        fmt(got) + ", tracked " + fmt(want);
            }
        }
    }
    MESSAGE(label << ": max |FK - tracked Leap position| over " << m.frames << " frames x " << kHandNodes
                  << " nodes = " << fmt(worst, 3) << " mm");
    INFO("worst: " << where);
    CHECK(worst <= kTrackTol);
}

struct PinchFiles {
    SolveResult result;
    Motion motion[2];  ///< rotation, position
    std::string path[2];
};

PinchFiles solve_pinch(ReferenceMode mode, const std::string& scratch) {
    PinchFiles p;
    const std::string dir = testutil::scratch_dir(scratch + "_" + to_string(mode));
    const Take take = read_leap_recording(testutil::data("corpus/leap/pinch-57fps.json"));
    SolveOptions opt;
    opt.reference = mode;
    p.result = solve(take, opt);
    REQUIRE(p.result.frames() > 100);
    p.motion[0] = to_motion(p.result, BvhChannels::Rotation);
    p.motion[1] = to_motion(p.result, BvhChannels::Position);
    p.path[0] = dir + "/rotation.bvh";
    p.path[1] = dir + "/position.bvh";
    return p;
}

void check_pinch(ReferenceMode mode) {
    require_readers();
    const PinchFiles p = solve_pinch(mode, "interop_bvh_pinch");
    for (int i = 0; i < 2; ++i) {
        const bool pos = i == 1;
        const std::string label = std::string("pinch-57fps ") + to_string(mode) + (pos ? " position" : " rotation");
        CAPTURE(label);
        const Motion& m = p.motion[i];
        REQUIRE(m.frames == p.result.frames());
        for (std::size_t n = 0; n < p.result.skeleton.joints.size(); ++n)
            CHECK(m.skeleton.find(p.result.skeleton.joints[n].name) >= 0);
        // The CLI check of position-mode files is the known failure below.
        const FileReport rep = check_written_file(label, m, p.path[i], true, !pos);
        CHECK(rep.added_end_sites == 0);
        CHECK(rep.nodes == static_cast<int>(m.skeleton.joints.size()));
        if (pos) check_track_positions(p.result, m, label);
    }
}

/// `three_differs`: the joints whose position channels three.js reads as
/// OFFSET + value where our FK (and assimp) replace OFFSET (docs/bvh.md 5.2);
/// empty = three.js must agree with our FK everywhere.
void check_corpus(const std::string& name, const std::vector<std::string>& three_differs) {
    require_readers();
    const std::string dir = testutil::scratch_dir("interop_bvh_corpus_" + fs::path(name).stem().string());
    const BvhReadResult in = read_bvh(testutil::data("corpus/bvh/" + name));
    const FileReport rep = check_written_file(name + " rewritten", in.motion, dir + "/" + name, three_differs.empty());
    CHECK(rep.differing[0] == three_differs);
    CHECK(rep.differing[1].empty());
    CHECK(rep.nodes >= static_cast<int>(in.motion.skeleton.joints.size()));
}

}  // namespace

TEST_CASE("interop: three.js, node and assimp are installed") {
    require_readers();
    auto r = testutil::run({"assimp", "version"});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
}

TEST_CASE("interop: pinch-57fps solved (first-frame reference) -> BVH, read by three.js and assimp") {
    check_pinch(ReferenceMode::FirstFrame);
}

TEST_CASE("interop: pinch-57fps solved (AnyBody horizontal reference) -> BVH, read by three.js and assimp") {
    check_pinch(ReferenceMode::AnyBodyHorizontal);
}

// Position-mode files carry OFFSET 0 on every joint (so three.js, which adds
// OFFSET to the channel values, agrees). assimp builds a placeholder skeleton
// mesh from the OFFSETs and aiProcess_FindInvalidData (used by `assimp info`)
// drops an all-degenerate one ("No meshes remaining"); the writer therefore
// gives the five tip End Sites a 1 mm OFFSET. This case guards that.
TEST_CASE("interop: assimp CLI loads position-mode BVH") {
    require_readers();
    for (ReferenceMode mode : {ReferenceMode::FirstFrame, ReferenceMode::AnyBodyHorizontal}) {
        const PinchFiles p = solve_pinch(mode, "interop_bvh_pinch_cli");
        write_bvh(p.path[1], p.motion[1]);
        check_assimp_cli(p.path[1], file_layout(p.motion[1].skeleton));
    }
}

// pymo_walk and rokoko_jesse_dance have a root OFFSET besides the root's
// position channels, and leapmotion_air_hand1 also a non-root 6-channel
// joint: three.js adds OFFSET to the channel values (docs/bvh.md 5.2), so it
// is compared with our FK of OFFSET + value there (the report gives how far
// that is from our own reading); assimp must agree with our FK everywhere.
TEST_CASE("interop: corpus pymo_walk.bvh rewritten by our writer") { check_corpus("pymo_walk.bvh", {"Hips"}); }
TEST_CASE("interop: corpus rokoko_jesse_dance.bvh rewritten by our writer") {
    check_corpus("rokoko_jesse_dance.bvh", {"Hips"});
}
TEST_CASE("interop: corpus leapmotion_air_hand1.bvh rewritten by our writer") {
    check_corpus("leapmotion_air_hand1.bvh", {"rForeArm", "rHand"});
}
