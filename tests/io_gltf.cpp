// glTF export (engine/formats/gltf/gltf.hpp): the files we write,
// read back with tinygltf and checked against the rules of docs/gltf.md
// 3-7 (min/max from the float32 data, unit and hemisphere-consistent
// quaternions, no byteStride/target on animation and IBM views, GLB padding,
// TRS only, one shared time accessor, LINEAR), the key times, node names,
// unit guesses, the generated mesh, bad input and the CLI. The independent
// readers (Khronos validator, three.js, assimp) are in interop_gltf.cpp.
#include "test_util.hpp"

#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/gltf/gltf.hpp"
#include "formats/leap/leap_recording.hpp"
#include "solve/solver.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>
#include <tiny_gltf.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>

using namespace rosemotion;
namespace fs = std::filesystem;

namespace {

const std::string kPinchLz = testutil::data("corpus/leap/pinch-57fps.json.lz");

SolveResult solve_pinch(ReferenceMode mode = ReferenceMode::FirstFrame) {
    SolveOptions opt;
    opt.reference = mode;
    return solve(read_leap_recording(kPinchLz), opt);
}

GltfOptions take_options(const SolveResult& r, bool skeleton_only = false) {
    GltfOptions o;
    o.frame = leap_gltf_frame();
    o.times_s = r.times_s;
    o.skeleton_only = skeleton_only;
    return o;
}

tinygltf::Model load_glb(const std::string& bytes) {
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool ok = loader.LoadBinaryFromMemory(
        &model, &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()), static_cast<unsigned>(bytes.size()));
    INFO("tinygltf: " << err << warn);
    REQUIRE(ok);
    CHECK(warn.empty());
    return model;
}

std::uint32_t u32(const std::string& b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
}

/// GLB container rules (docs/gltf.md 7): header, chunk lengths, padding.
void check_glb_layout(const std::string& glb) {
    REQUIRE(glb.size() >= 28);
    CHECK(u32(glb, 0) == 0x46546C67u);
    CHECK(u32(glb, 4) == 2u);
    CHECK(u32(glb, 8) == glb.size());
    const std::uint32_t json_len = u32(glb, 12);
    CHECK(u32(glb, 16) == 0x4E4F534Au);
    CHECK(json_len % 4 == 0);
    const std::string json = glb.substr(20, json_len);
    const std::size_t end = json.find_last_not_of(' ');
    REQUIRE(end != std::string::npos);
    CHECK(json[end] == '}');
    CHECK(json_len - (end + 1) < 4);
    const auto j = nlohmann::json::parse(json.substr(0, end + 1));
    CHECK_FALSE(j["buffers"][0].contains("uri"));
    const std::size_t bin_at = 20 + json_len;
    REQUIRE(glb.size() >= bin_at + 8);
    const std::uint32_t bin_len = u32(glb, bin_at);
    CHECK(u32(glb, bin_at + 4) == 0x004E4942u);
    CHECK(bin_len % 4 == 0);
    CHECK(bin_at + 8 + bin_len == glb.size());
    const std::uint64_t byte_length = j["buffers"][0]["byteLength"].get<std::uint64_t>();
    CHECK(byte_length <= bin_len);
    CHECK(bin_len - byte_length <= 3);
}

template <class T>
std::vector<double> read_accessor(const tinygltf::Model& m, const tinygltf::Accessor& a) {
    const tinygltf::BufferView& v = m.bufferViews[static_cast<std::size_t>(a.bufferView)];
    const auto& buf = m.buffers[static_cast<std::size_t>(v.buffer)].data;
    const std::size_t comps =
        static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
    std::vector<double> out(a.count * comps);
    REQUIRE(v.byteOffset + a.byteOffset + out.size() * sizeof(T) <= buf.size());
    REQUIRE(a.byteOffset + out.size() * sizeof(T) <= v.byteLength);
    for (std::size_t i = 0; i < out.size(); ++i) {
        T x;
        std::memcpy(&x, buf.data() + v.byteOffset + a.byteOffset + i * sizeof(T), sizeof(T));
        out[i] = static_cast<double>(x);
    }
    return out;
}

std::vector<double> accessor_values(const tinygltf::Model& m, int index) {
    const tinygltf::Accessor& a = m.accessors[static_cast<std::size_t>(index)];
    switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT:
            return read_accessor<float>(m, a);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            return read_accessor<std::uint8_t>(m, a);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
            return read_accessor<std::uint16_t>(m, a);
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
            return read_accessor<std::uint32_t>(m, a);
        default:
            FAIL("unexpected component type " << a.componentType);
            return {};
    }
}

struct RuleReport {
    int joints_checked = 0, rotation_channels = 0, translation_channels = 0, keys = 0;
    bool skinned = false;
};

/// docs/gltf.md 3-7 over a loaded model. `joint_count`: nodes 0..n-1 are joints.
RuleReport check_rules(const tinygltf::Model& m, int joint_count) {
    RuleReport rep;
    CHECK(m.asset.version == "2.0");
    // Accessors: min/max on every one, equal to the stored values' bounds.
    for (std::size_t i = 0; i < m.accessors.size(); ++i) {
        const auto& a = m.accessors[i];
        CAPTURE(i);
        const std::size_t comps =
            static_cast<std::size_t>(tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type)));
        REQUIRE(a.minValues.size() == comps);
        REQUIRE(a.maxValues.size() == comps);
        const auto v = accessor_values(m, static_cast<int>(i));
        std::vector<double> lo(comps, 1e300), hi(comps, -1e300);
        for (std::size_t k = 0; k < v.size(); ++k) {
            REQUIRE(std::isfinite(v[k]));
            lo[k % comps] = std::min(lo[k % comps], v[k]);
            hi[k % comps] = std::max(hi[k % comps], v[k]);
        }
        for (std::size_t c = 0; c < comps; ++c) {
            CHECK(a.minValues[c] == lo[c]);
            CHECK(a.maxValues[c] == hi[c]);
        }
        CHECK(a.byteOffset % 4 == 0);
        CHECK(m.bufferViews[static_cast<std::size_t>(a.bufferView)].byteOffset % 4 == 0);
    }
    // Nodes: TRS only, unit rotations, sanitised unique names, one parent each.
    std::set<std::string> names;
    std::vector<int> parent_count(m.nodes.size(), 0);
    for (const auto& n : m.nodes) {
        CHECK(n.matrix.empty());
        CHECK(n.scale.empty());
        if (!n.rotation.empty()) {
            REQUIRE(n.rotation.size() == 4);
            const double l = std::hypot(n.rotation[0], n.rotation[1], n.rotation[2]) + 0 * n.rotation[3];
            CHECK(std::abs(std::sqrt(l * l + n.rotation[3] * n.rotation[3]) - 1) < 1e-6);
        }
        CHECK(names.insert(n.name).second);
        CHECK(n.name.find_first_of(".:/[] \t") == std::string::npos);
        for (int c : n.children) ++parent_count[static_cast<std::size_t>(c)];
    }
    for (int c : parent_count) CHECK(c <= 1);
    REQUIRE(m.scenes.size() == 1);
    for (int root : m.scenes[0].nodes) CHECK(parent_count[static_cast<std::size_t>(root)] == 0);

    std::set<int> animation_views, ibm_views;
    // One animation, a single shared time input, LINEAR, one channel per (node, path).
    if (!m.animations.empty()) {
        REQUIRE(m.animations.size() == 1);
        const auto& anim = m.animations[0];
        const int input = anim.samplers.at(0).input;
        const auto& in = m.accessors[static_cast<std::size_t>(input)];
        CHECK(in.type == TINYGLTF_TYPE_SCALAR);
        CHECK(in.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
        const auto t = accessor_values(m, input);
        rep.keys = static_cast<int>(t.size());
        REQUIRE(!t.empty());
        CHECK(t[0] == 0.0);
        for (std::size_t k = 1; k < t.size(); ++k) CHECK(t[k] > t[k - 1]);
        animation_views.insert(in.bufferView);
        std::set<std::pair<int, std::string>> targets;
        for (const auto& s : anim.samplers) {
            CHECK(s.input == input);
            CHECK(s.interpolation == "LINEAR");
            CHECK(m.accessors[static_cast<std::size_t>(s.output)].count == in.count);
            animation_views.insert(m.accessors[static_cast<std::size_t>(s.output)].bufferView);
        }
        for (const auto& c : anim.channels) {
            CHECK(targets.insert({c.target_node, c.target_path}).second);
            CHECK(c.target_node < joint_count);
            const auto& out =
                m.accessors[static_cast<std::size_t>(anim.samplers[static_cast<std::size_t>(c.sampler)].output)];
            CHECK(out.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
            if (c.target_path == "rotation") {
                ++rep.rotation_channels;
                CHECK(out.type == TINYGLTF_TYPE_VEC4);
                const auto q = accessor_values(m, anim.samplers[static_cast<std::size_t>(c.sampler)].output);
                for (std::size_t k = 0; k < q.size(); k += 4) {
                    const double len =
                        std::sqrt(q[k] * q[k] + q[k + 1] * q[k + 1] + q[k + 2] * q[k + 2] + q[k + 3] * q[k + 3]);
                    CHECK(std::abs(len - 1) < 1e-6);
                    if (k > 0)
                        CHECK(q[k] * q[k - 4] + q[k + 1] * q[k - 3] + q[k + 2] * q[k - 2] + q[k + 3] * q[k - 1] >= 0);
                }
            } else {
                CHECK(c.target_path == "translation");
                CHECK(out.type == TINYGLTF_TYPE_VEC3);
                ++rep.translation_channels;
            }
        }
    }
    // Skin: MAT4 float IBMs, one per joint, last row 0 0 0 1; mesh node at the root without TRS.
    if (!m.skins.empty()) {
        rep.skinned = true;
        REQUIRE(m.skins.size() == 1);
        const auto& skin = m.skins[0];
        CHECK(static_cast<int>(skin.joints.size()) == joint_count);
        const auto& ibm = m.accessors[static_cast<std::size_t>(skin.inverseBindMatrices)];
        CHECK(ibm.type == TINYGLTF_TYPE_MAT4);
        CHECK(ibm.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT);
        CHECK(ibm.count == skin.joints.size());
        ibm_views.insert(ibm.bufferView);
        const auto v = accessor_values(m, skin.inverseBindMatrices);
        for (std::size_t k = 0; k < v.size(); k += 16) {
            CHECK(v[k + 3] == 0.0);
            CHECK(v[k + 7] == 0.0);
            CHECK(v[k + 11] == 0.0);
            CHECK(v[k + 15] == 1.0);
        }
        int mesh_nodes = 0;
        for (std::size_t i = 0; i < m.nodes.size(); ++i) {
            const auto& n = m.nodes[i];
            if (n.mesh < 0) continue;
            ++mesh_nodes;
            CHECK(n.skin == 0);
            CHECK(n.translation.empty());
            CHECK(n.rotation.empty());
            CHECK(parent_count[i] == 0);
            for (const auto& prim : m.meshes[static_cast<std::size_t>(n.mesh)].primitives) {
                CHECK(prim.mode == TINYGLTF_MODE_TRIANGLES);
                for (const char* attr : {"POSITION", "NORMAL", "JOINTS_0", "WEIGHTS_0"})
                    REQUIRE(prim.attributes.count(attr));
                const auto nrm = accessor_values(m, prim.attributes.at("NORMAL"));
                for (std::size_t k = 0; k < nrm.size(); k += 3)
                    CHECK(std::abs(std::sqrt(nrm[k] * nrm[k] + nrm[k + 1] * nrm[k + 1] + nrm[k + 2] * nrm[k + 2]) - 1) <
                          1e-6);
                const auto w = accessor_values(m, prim.attributes.at("WEIGHTS_0"));
                const auto j = accessor_values(m, prim.attributes.at("JOINTS_0"));
                REQUIRE(w.size() == j.size());
                for (std::size_t k = 0; k < w.size(); k += 4) {
                    float sum = 0;
                    for (int c = 0; c < 4; ++c) {
                        CHECK(w[k + c] >= 0);
                        CHECK(j[k + c] < static_cast<double>(skin.joints.size()));
                        sum += static_cast<float>(w[k + c]);
                    }
                    CHECK(std::abs(sum - 1.0f) <= 4 * 2e-7f);
                }
                for (const auto& [name, acc] : prim.attributes)
                    CHECK(m.bufferViews[static_cast<std::size_t>(m.accessors[static_cast<std::size_t>(acc)].bufferView)]
                              .target == TINYGLTF_TARGET_ARRAY_BUFFER);
                CHECK(m.bufferViews[static_cast<std::size_t>(
                                        m.accessors[static_cast<std::size_t>(prim.indices)].bufferView)]
                          .target == TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
            }
        }
        CHECK(mesh_nodes == 1);
    }
    // No byteStride and no target on animation or IBM views; no view shared by two kinds.
    for (int v : animation_views) {
        CHECK(m.bufferViews[static_cast<std::size_t>(v)].byteStride == 0);
        CHECK(m.bufferViews[static_cast<std::size_t>(v)].target == 0);
        CHECK(ibm_views.count(v) == 0);
    }
    for (int v : ibm_views) {
        CHECK(m.bufferViews[static_cast<std::size_t>(v)].byteStride == 0);
        CHECK(m.bufferViews[static_cast<std::size_t>(v)].target == 0);
    }
    std::map<int, int> view_users;
    for (const auto& a : m.accessors) ++view_users[a.bufferView];
    for (const auto& [v, users] : view_users) CHECK(users == 1);
    rep.joints_checked = joint_count;
    return rep;
}

}  // namespace

TEST_CASE("gltf: a solved take as GLB follows docs/gltf.md 3-7 (skinned and skeleton-only)") {
    const SolveResult r = solve_pinch();
    for (BvhChannels ch : {BvhChannels::Rotation, BvhChannels::Position})
        for (bool skeleton_only : {false, true}) {
            CAPTURE(skeleton_only);
            CAPTURE(ch == BvhChannels::Position);
            const Motion m = to_motion(r, ch);
            GltfExportInfo info;
            const GltfFiles f = format_gltf(m, take_options(r, skeleton_only), {}, &info);
            check_glb_layout(f.glb);
            const tinygltf::Model model = load_glb(f.glb);
            const RuleReport rep = check_rules(model, info.joints);
            CHECK(info.joints == static_cast<int>(m.skeleton.joints.size()));
            CHECK(rep.keys == r.frames());
            CHECK(info.dropped_frames == 0);
            CHECK(rep.skinned == !skeleton_only);
            // One rotation channel per joint with rotation channels; translation where it has positions.
            int rot = 0, pos = 0;
            for (const Joint& j : m.skeleton.joints) {
                bool has_r = false, has_p = false;
                for (Channel c : j.channels) (is_rotation(c) ? has_r : has_p) = true;
                rot += has_r;
                pos += has_p;
            }
            CHECK(rep.rotation_channels == rot);
            CHECK(rep.translation_channels == pos);
            CHECK(rot == (ch == BvhChannels::Rotation ? 22 : 27));
            CHECK(pos == (ch == BvhChannels::Rotation ? 1 : 27));
            for (int j = 0; j < info.joints; ++j)
                CHECK(model.nodes[static_cast<std::size_t>(j)].name ==
                      m.skeleton.joints[static_cast<std::size_t>(j)].name);
            CHECK(model.nodes.size() == static_cast<std::size_t>(info.nodes));
            CHECK(info.nodes == info.joints + (skeleton_only ? 0 : 1));
            if (!skeleton_only) {
                CHECK(info.vertices > 1000);
                CHECK(info.triangles > 2000);
            }
        }
}

TEST_CASE("gltf: key times are the take's timestamps as float32, the static pose is the first key") {
    const SolveResult r = solve_pinch();
    const Motion m = to_motion(r, BvhChannels::Rotation);
    GltfExportInfo info;
    const tinygltf::Model model = load_glb(format_gltf(m, take_options(r), {}, &info).glb);
    const auto& anim = model.animations.at(0);
    const auto t = accessor_values(model, anim.samplers.at(0).input);
    REQUIRE(t.size() == r.times_s.size());
    double worst_gap_dev = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
        CHECK(t[k] == static_cast<double>(static_cast<float>(r.times_s[k])));
        CHECK(info.key_times[k] == static_cast<float>(r.times_s[k]));
        CHECK(info.key_frames[k] == static_cast<int>(k));
        if (k > 0) worst_gap_dev = std::max(worst_gap_dev, std::abs((t[k] - t[k - 1]) - 1.0 / r.fps));
    }
    // The recording's frame gaps are not uniform, so 1/fps times would differ.
    MESSAGE("pinch-57fps: largest |gap - 1/fps| over the timestamps " << worst_gap_dev * 1e3 << " ms");
    CHECK(worst_gap_dev > 1e-4);
    // The joint nodes' static rotation equals key 0 of their channel.
    for (const auto& c : anim.channels) {
        if (c.target_path != "rotation") continue;
        const auto q = accessor_values(model, anim.samplers[static_cast<std::size_t>(c.sampler)].output);
        const auto& n = model.nodes[static_cast<std::size_t>(c.target_node)];
        const std::vector<double> rot = n.rotation.empty() ? std::vector<double>{0, 0, 0, 1} : n.rotation;
        for (int i = 0; i < 4; ++i) CHECK(rot[static_cast<std::size_t>(i)] == q[static_cast<std::size_t>(i)]);
    }
}

TEST_CASE("gltf: frames whose float32 time does not increase are dropped, never written out of order") {
    const BvhReadResult bvh = read_bvh(testutil::data("corpus/bvh/leapmotion_air_hand1.bvh"));
    Motion m = bvh.motion;
    REQUIRE(m.frames >= 6);
    GltfOptions o;
    o.frame.metres_per_unit = 0.001;
    o.skeleton_only = true;
    // A repeated stamp, one going back, and two that only differ beyond float32 resolution at 1e6 s.
    o.times_s.assign(static_cast<std::size_t>(m.frames), 0);
    for (int f = 0; f < m.frames; ++f) o.times_s[static_cast<std::size_t>(f)] = 5.0 + f * 0.04;
    o.times_s[2] = o.times_s[1];
    o.times_s[4] = o.times_s[2];
    GltfExportInfo info;
    load_glb(format_gltf(m, o, {}, &info).glb);
    CHECK(info.dropped_frames == 2);
    CHECK(info.key_frames[1] == 1);
    CHECK(info.key_frames[2] == 3);
    CHECK(info.key_frames[3] == 5);
    CHECK(info.key_times[0] == 0.0f);
    for (std::size_t k = 1; k < info.key_times.size(); ++k) CHECK(info.key_times[k] > info.key_times[k - 1]);

    o.times_s.assign(static_cast<std::size_t>(m.frames), 0);
    for (int f = 1; f < m.frames; ++f) o.times_s[static_cast<std::size_t>(f)] = 1e6 + f * 1e-3;
    format_gltf(m, o, {}, &info);
    CHECK(info.keys < m.frames);
    CHECK(info.keys >= 2);
    for (std::size_t k = 1; k < info.key_times.size(); ++k) CHECK(info.key_times[k] > info.key_times[k - 1]);
}

TEST_CASE("gltf: .gltf + .bin hold the same model as the GLB, the buffer named relative and percent-encoded") {
    const SolveResult r = solve_pinch(ReferenceMode::AnyBodyHorizontal);
    const Motion m = to_motion(r, BvhChannels::Rotation);
    const std::string dir = testutil::scratch_dir("gltf-files");
    const std::string path = dir + "/my hand.gltf";
    const GltfExportInfo info = write_gltf(path, m, take_options(r));
    REQUIRE(fs::exists(dir + "/my hand.bin"));
    CHECK(fs::file_size(dir + "/my hand.bin") == info.bin_bytes);
    CHECK(fs::file_size(path) == info.file_bytes);
    const auto j = nlohmann::json::parse(read_file(path));
    CHECK(j["buffers"][0]["uri"] == "my%20hand.bin");
    CHECK(j["buffers"][0]["byteLength"] == info.bin_bytes);
    tinygltf::TinyGLTF loader;
    tinygltf::Model from_gltf;
    std::string err, warn;
    // tinygltf does not decode %20 (its Buffer::uri note); give it a copy without the space.
    const std::string plain = dir + "/hand.gltf";
    write_gltf(plain, m, take_options(r));
    REQUIRE(loader.LoadASCIIFromFile(&from_gltf, &err, &warn, plain));
    const tinygltf::Model from_glb = load_glb(format_gltf(m, take_options(r)).glb);
    CHECK(from_gltf.buffers[0].data == from_glb.buffers[0].data);
    CHECK(from_gltf.accessors.size() == from_glb.accessors.size());
    CHECK(from_gltf.nodes.size() == from_glb.nodes.size());
    check_rules(from_gltf, info.joints);
    // Nothing else in the folder: no temporary left behind.
    CHECK(testutil::list_dir(dir).size() == 4);
}

TEST_CASE("gltf: node names are safe for three.js and unique") {
    Skeleton sk;
    for (const char* n : {"mixamorig:Hips", "a.b", "x/y[0]", "with space", "", "dup", "dup", "dup_2", "ok-name"}) {
        Joint j;
        j.name = n;
        j.parent = sk.joints.empty() ? -1 : 0;
        sk.joints.push_back(j);
    }
    const auto names = gltf_joint_names(sk);
    const std::vector<std::string> want = {"mixamorig_Hips", "a_b",     "x_y_0_", "with_space", "joint", "dup",
                                           "dup_2",          "dup_2_2", "ok-name"};
    CHECK(names == want);
    // A corpus file with colons in every name.
    const BvhReadResult mixamo = read_bvh(testutil::data("corpus/bvh/mixamo_20tab_freebvh.bvh"));
    GltfOptions o;
    o.frame.metres_per_unit = 0.01;
    GltfExportInfo info;
    const tinygltf::Model model = load_glb(format_gltf(mixamo.motion, o, {}, &info).glb);
    check_rules(model, info.joints);
    CHECK(model.nodes[0].name == "mixamorig_Hips");
}

TEST_CASE("gltf: documented unit and up-axis guesses for the corpus BVH files") {
    struct Want {
        const char* file;
        const char* unit;
        UpAxis up;
    };
    // The guess picks the unit that makes a body ~1.7 m and a hand ~0.2 m across.
    const Want wants[] = {
        {"cmu_01_01_mb.bvh", "CMU unit", UpAxis::Y},
        {"cmu_3dsmax_jumping_jacks.bvh", "CMU unit", UpAxis::Y},
        {"mocapbank_crlf.bvh", "cm", UpAxis::Y},
        {"mixamo_20tab_freebvh.bvh", "cm", UpAxis::Y},
        {"rokoko_jesse_dance.bvh", "cm", UpAxis::Y},
        {"odd_animutils_frametime_18digits.bvh", "cm", UpAxis::Y},
        {"odd_sl_run_cr_only.bvh", "in", UpAxis::Y},
        {"pymo_walk.bvh", "in", UpAxis::Y},
        {"fair1_dab.bvh", "in", UpAxis::Z},
        {"leapmotion_air_hand1.bvh", "mm", UpAxis::Y},
        {"odd_leapmotion_hello_world_frames_mismatch.bvh", "mm", UpAxis::Y},
    };
    for (const Want& w : wants) {
        CAPTURE(w.file);
        const UnitGuess g = guess_bvh_frame(read_bvh(testutil::data(std::string("corpus/bvh/") + w.file)).motion);
        CAPTURE(g.reason);
        CHECK(g.unit == w.unit);
        CHECK(g.up == w.up);
    }
    // Our own hand BVH: mm by its skeleton, whatever its size.
    const SolveResult r = solve_pinch();
    const Motion m = to_motion(r, BvhChannels::Position);
    CHECK(is_hand_skeleton(m.skeleton));
    CHECK(guess_bvh_frame(m).unit == "mm");
    CHECK_FALSE(is_hand_skeleton(read_bvh(testutil::data("corpus/bvh/leapmotion_air_hand1.bvh")).motion.skeleton));
    // Z up turns +Z into +Y, keeping the frame right-handed.
    const Mat3 zu = up_axis_rotation(UpAxis::Z);
    CHECK(zu * Vec3{0, 0, 1} == Vec3{0, 1, 0});
    CHECK(determinant(zu) == 1.0);
}

namespace {

/// Distance from p to the segment a-b.
Vec3 closest_on_segment(Vec3 p, Vec3 a, Vec3 b) {
    const Vec3 d = b - a;
    const double t = std::clamp(dot(p - a, d) / dot(d, d), 0.0, 1.0);
    return a + d * t;
}

void check_mesh(const Skeleton& sk, const std::vector<Vec3>& bind, const TubeMesh& mesh) {
    REQUIRE(!mesh.tubes.empty());
    REQUIRE(mesh.positions.size() == mesh.normals.size());
    REQUIRE(mesh.positions.size() == mesh.weights.size());
    REQUIRE(mesh.indices.size() % 3 == 0);
    int inward = 0, flipped = 0;
    for (const Tube& t : mesh.tubes) {
        CHECK(sk.joints[static_cast<std::size_t>(t.child)].parent == t.joint);
        CHECK(t.radius_a > 0);
        CHECK(t.radius_b > 0);
        CHECK(std::abs(dot(t.width_axis, normalized(t.b - t.a))) < 1e-9);
        // The tube lies along its bone in the bind pose.
        CHECK(norm(t.a - bind[static_cast<std::size_t>(t.joint)]) < 1e-12);
        CHECK(norm(cross(normalized(t.b - t.a), normalized(bind[static_cast<std::size_t>(t.child)] - t.a))) < 1e-9);
        for (int v = t.first_vertex; v < t.first_vertex + t.vertex_count; ++v) {
            const Vec3 p = mesh.positions[static_cast<std::size_t>(v)];
            const Vec3 out = p - closest_on_segment(p, t.a, t.b);
            if (dot(mesh.normals[static_cast<std::size_t>(v)], out) <= 0) ++inward;
            const auto& w = mesh.weights[static_cast<std::size_t>(v)];
            const auto& j = mesh.joints[static_cast<std::size_t>(v)];
            CHECK(j[0] == t.joint);
            CHECK(w[0] >= 0.5f);  // the own joint dominates
            CHECK(w[0] + w[1] + w[2] + w[3] == doctest::Approx(1.0f).epsilon(1e-7));
            for (int c = 0; c < 4; ++c) {
                CHECK(w[static_cast<std::size_t>(c)] >= 0);
                if (w[static_cast<std::size_t>(c)] == 0.0f) CHECK(j[static_cast<std::size_t>(c)] == 0);
            }
            // Blend partners are the parent and the child of the tube's joint.
            if (w[1] > 0) CHECK(j[1] == sk.joints[static_cast<std::size_t>(t.joint)].parent);
            if (w[2] > 0) CHECK(j[2] == t.child);
        }
    }
    // Faces wind counter-clockwise seen from outside: their normal agrees with the vertex normals.
    for (std::size_t i = 0; i < mesh.indices.size(); i += 3) {
        const Vec3 a = mesh.positions[mesh.indices[i]], b = mesh.positions[mesh.indices[i + 1]],
                   c = mesh.positions[mesh.indices[i + 2]];
        const Vec3 fn = cross(b - a, c - a);
        const Vec3 vn =
            mesh.normals[mesh.indices[i]] + mesh.normals[mesh.indices[i + 1]] + mesh.normals[mesh.indices[i + 2]];
        if (!(dot(fn, vn) > 0)) ++flipped;
    }
    CHECK(inward == 0);
    CHECK(flipped == 0);
    for (const Vec3& n : mesh.normals) CHECK(std::abs(norm(n) - 1) < 1e-12);
}

std::vector<Vec3> bind_positions(const Motion& m, const GltfFrame& frame) {
    std::vector<JointPose> poses;
    forward_kinematics(m, 0, poses);
    std::vector<Vec3> out;
    for (const JointPose& p : poses) out.push_back(frame.to_gltf(p.position));
    return out;
}

}  // namespace

TEST_CASE("gltf: the generated hand mesh: a capsule per bone, none from Leap_Root, outward normals, blended weights") {
    const SolveResult r = solve_pinch();
    const Motion m = to_motion(r, BvhChannels::Rotation);
    const auto bind = bind_positions(m, leap_gltf_frame());
    const TubeMesh mesh = make_tube_mesh(m.skeleton, bind);
    check_mesh(m.skeleton, bind, mesh);
    // 27 nodes: every bone but Leap_Root -> elbow.
    CHECK(mesh.tubes.size() == 25);
    for (const Tube& t : mesh.tubes) CHECK(m.skeleton.joints[static_cast<std::size_t>(t.joint)].name != "Leap_Root");
    // Finger tubes taper and are thinner than the forearm; tips end at the tip joint.
    int tips = 0, blended = 0;
    for (const Tube& t : mesh.tubes) {
        CHECK(t.radius_b <= t.radius_a);
        CHECK(t.radius_a <= 0.032 * 1.6);
        if (hand_node_is_end(t.child)) {
            ++tips;
            CHECK(norm(t.b + normalized(t.b - t.a) * t.radius_b - bind[static_cast<std::size_t>(t.child)]) < 1e-9);
        }
    }
    for (const auto& w : mesh.weights) blended += w[1] > 0 || w[2] > 0;
    CHECK(tips == 5);
    CHECK(blended > static_cast<int>(mesh.weights.size()) / 5);
    // The position-mode skeleton (with _End sites) gives the same tubes.
    const Motion mp = to_motion(r, BvhChannels::Position);
    const TubeMesh mesh_p = make_tube_mesh(mp.skeleton, bind_positions(mp, leap_gltf_frame()));
    CHECK(mesh_p.tubes.size() == 25);
}

TEST_CASE("gltf: the generated body mesh: one capsule per bone of a full-body BVH, torso thicker than fingers") {
    const Motion m = read_bvh(testutil::data("corpus/bvh/rokoko_jesse_dance.bvh")).motion;
    GltfFrame frame;
    frame.metres_per_unit = 0.01;
    const auto bind = bind_positions(m, frame);
    const TubeMesh mesh = make_tube_mesh(m.skeleton, bind);
    check_mesh(m.skeleton, bind, mesh);
    int bones = 0;
    for (const Joint& j : m.skeleton.joints) bones += j.parent >= 0;
    CHECK(mesh.tubes.size() >= static_cast<std::size_t>(bones) * 9 / 10);
    double spine = 0, finger = 1;
    for (const Tube& t : mesh.tubes) {
        const std::string& n = m.skeleton.joints[static_cast<std::size_t>(t.child)].name;
        if (n.find("Spine") != std::string::npos) spine = std::max(spine, t.radius_a);
        if (n.find("Index") != std::string::npos) finger = std::min(finger, t.radius_a);
    }
    MESSAGE("rokoko_jesse_dance: largest spine radius " << spine << " m, smallest index-finger radius " << finger
                                                        << " m");
    CHECK(spine > 0.06);
    CHECK(finger < 0.012);
}

TEST_CASE("gltf: bad input is refused with a message, nothing written") {
    const std::string dir = testutil::scratch_dir("gltf-bad");
    Motion m = read_bvh(testutil::data("corpus/bvh/leapmotion_air_hand1.bvh")).motion;
    GltfOptions o;
    m.values[7] = std::nan("");
    CHECK_THROWS_WITH_AS(write_gltf(dir + "/a.glb", m, o), doctest::Contains("not finite"), std::invalid_argument);
    m.values[7] = 0;
    o.times_s = {0, 1};
    CHECK_THROWS_WITH_AS(write_gltf(dir + "/a.glb", m, o), doctest::Contains("times_s"), std::invalid_argument);
    o.times_s.clear();
    CHECK_THROWS_AS(write_gltf(dir + "/a.obj", m, o), std::invalid_argument);
    o.frame.metres_per_unit = 0;
    CHECK_THROWS_AS(write_gltf(dir + "/a.glb", m, o), std::invalid_argument);
    CHECK(testutil::list_dir(dir).empty());
    o.frame.metres_per_unit = 0.001;
    CHECK_THROWS_AS(write_gltf(dir + "/missing/a.gltf", m, o), std::runtime_error);
    CHECK(testutil::list_dir(dir).empty());
}

TEST_CASE("cli: convert to .glb and .gltf, options, messages and failures") {
    using testutil::run;
    const std::string dir = testutil::scratch_dir("cli-gltf");
    auto r = run({testutil::exe(), "convert", kPinchLz, dir + "/p.glb"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("133 keys") != std::string::npos);
    CHECK(r.out.find("skinned mesh") != std::string::npos);
    check_glb_layout(read_file(dir + "/p.glb"));
    r = run({testutil::exe(), "convert", kPinchLz, dir + "/s.gltf", "--skeleton-only", "--range", "10:40"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("31 keys") != std::string::npos);
    CHECK(r.out.find("skeleton only") != std::string::npos);
    CHECK(fs::exists(dir + "/s.bin"));
    const auto j = nlohmann::json::parse(read_file(dir + "/s.gltf"));
    CHECK_FALSE(j.contains("meshes"));
    CHECK_FALSE(j.contains("skins"));

    // A BVH: the unit guess is printed and --unit-scale / --up override it.
    const std::string bvh = testutil::data("corpus/bvh/mocapbank_crlf.bvh");
    r = run({testutil::exe(), "convert", bvh, dir + "/m.glb"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("taken as cm") != std::string::npos);
    const tinygltf::Model cm = load_glb(read_file(dir + "/m.glb"));
    r = run({testutil::exe(), "convert", bvh, dir + "/m2.glb", "--unit-scale", "0.001", "--up", "z"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("--unit-scale") != std::string::npos);
    const tinygltf::Model mm = load_glb(read_file(dir + "/m2.glb"));
    const Motion motion = read_bvh(bvh).motion;
    const Joint& root = motion.skeleton.joints[0];
    Vec3 t0;
    for (std::size_t c = 0; c < root.channels.size(); ++c)
        if (!is_rotation(root.channels[c])) t0[channel_axis(root.channels[c])] = motion.frame(0)[c];
    // Root translation: x 0.01 (cm) vs x 0.001 turned Z-up -> Y-up.
    REQUIRE(cm.nodes[0].translation.size() == 3);
    CHECK(cm.nodes[0].translation[1] == static_cast<double>(static_cast<float>(t0.y * 0.01)));
    CHECK(mm.nodes[0].translation[1] == static_cast<double>(static_cast<float>(t0.z * 0.001)));
    CHECK(mm.nodes[0].translation[2] == static_cast<double>(static_cast<float>(-t0.y * 0.001)));

    // Failures: glTF options on another format, bad output folder, bad input.
    r = run({testutil::exe(), "convert", kPinchLz, dir + "/x.bvh", "--skeleton-only"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("glTF output") != std::string::npos);
    r = run({testutil::exe(), "convert", kPinchLz, dir + "/x.glb", "--unit-scale", "-1"});
    CHECK(r.exit_code == 2);
    r = run({testutil::exe(), "convert", kPinchLz, dir + "/nope/x.gltf"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("x.bin") != std::string::npos);
    const std::string keep = dir + "/p.glb";
    const std::string before = read_file(keep);
    r = run({testutil::exe(), "convert", testutil::data("corpus/leap/pinch-57fps.json"), keep, "--range", "500:600"});
    CHECK(r.exit_code == 2);
    CHECK(read_file(keep) == before);
    std::set<std::string> files;
    for (const auto& e : fs::directory_iterator(dir)) files.insert(e.path().filename().string());
    CHECK(files == std::set<std::string>{"m.glb", "m2.glb", "p.glb", "s.bin", "s.gltf"});

    r = run({testutil::exe(), "convert", "--help"});
    for (const char* s : {".glb", ".gltf", "--skeleton-only", "--unit-scale", "--up"})
        CHECK(r.out.find(s) != std::string::npos);
}
