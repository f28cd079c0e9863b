#include "commands.hpp"
#include "formats/bvh/bvh_hands.hpp"
#include "formats/input.hpp"
#include "formats/take/take_file.hpp"
#include "model/frame_store.hpp"

#include "edit/edit_input.hpp"
#include "solve/metacarpals.hpp"
#include "solve/solver.hpp"
#include "solve/track_cache.hpp"
#include "util/error.hpp"

#include <filesystem>

#include <cctype>
#include <cstdio>
#include <set>

namespace rosemotion::app {

namespace {

// An edit (.rmedit): the header, the source's hash state, then (when the
// source is there and unchanged) the replayed edit. A missing or changed
// source is printed, then reported as bad input (exit 2).
int run_info_edit(const std::string& path) {
    const EditHeader h = EditFile::read_header(path);
    std::printf("file:       %s\n", path.c_str());
    std::printf("format:     rosemotion edit, version %d (written by %s)\n", h.version,
                h.writer.empty() ? "?" : h.writer.c_str());
    std::printf("source:     %s (%d frames, %lld bytes)\n", h.source.path.c_str(), h.source.frames,
                static_cast<long long>(h.source.bytes));
    if (!std::filesystem::exists(h.source.path)) {
        std::printf("hash:       %s, source MISSING\n", hash_text(h.source.hash).c_str());
    } else {
        std::int64_t bytes = 0;
        const std::uint64_t actual = hash_file(h.source.path, &bytes);
        const bool same = actual == h.source.hash && bytes == h.source.bytes;
        std::printf(
            "hash:       %s, %s\n", hash_text(h.source.hash).c_str(),
            same ? "matches the source"
                 : ("source CHANGED (now " + hash_text(actual) + ", " + std::to_string(bytes) + " bytes)").c_str());
    }
    std::fflush(stdout);
    const OpenedEdit e = open_edit_input(path);  // throws InputError for a missing or changed source
    for (auto& w : e.file->warnings()) std::printf("warning:    %s\n", w.c_str());
    const EditState& st = e.session().state();
    std::printf("settings:   %s hand, %s reference\n", to_string(st.settings.hand), to_string(st.settings.reference));
    std::printf("clips:      %zu (current: %d)\n", st.clips.size(), st.current + 1);
    for (std::size_t i = 0; i < st.clips.size(); ++i) {
        const Clip& c = st.clips[i];
        std::printf("  clip %zu%s%s: %d frames in %zu segments:", i + 1, c.name().empty() ? "" : " ", c.name().c_str(),
                    c.frames(), c.segments().size());
        for (std::size_t k = 0; k < c.segments().size() && k < 8; ++k)
            std::printf(" [%d, %d]", c.segments()[k].first + 1, c.segments()[k].last + 1);
        std::printf("%s\n", c.segments().size() > 8 ? " ..." : "");
    }
    const Clip& c = e.clip();
    std::printf("in/out:     frames %d..%d of the clip (%zu frames)%s\n", c.in() + 1, c.out() + 1,
                e.source_frames.size(), c.has_in_out() ? "" : " (the whole clip)");
    std::printf("markers:    %zu\n", c.markers().size());
    for (const Marker& m : c.markers())
        std::printf("  #%d \"%s\" at source frame %d (clip frame %d)\n", m.id, m.label.c_str(), m.source_frame + 1,
                    c.marker_position(m) + 1);
    const History& hist = e.session().history();
    std::printf("history:    %d steps (%d undone), %d journal lines\n", hist.done_count(), hist.undone_count(),
                h.journal_lines);
    return 0;
}

int print_bvh_info(const std::string& path, const BvhReadResult& bvh) {
    const Motion& m = bvh.motion;
    int joints = 0, ends = 0;
    for (auto& j : m.skeleton.joints) (j.end_site ? ends : joints)++;
    std::printf("file:       %s\n", path.c_str());
    std::printf("format:     BVH\n");
    std::printf("frames:     %d\n", m.frames);
    std::printf("duration:   %.6f s\n", m.frames > 1 ? (m.frames - 1) * m.frame_time_s : 0.0);
    std::printf("frame rate: %.6g fps (Frame Time %.9g s)\n", m.frame_time_s > 0 ? 1.0 / m.frame_time_s : 0.0,
                m.frame_time_s);
    std::printf("joints:     %d joints + %d end sites, %d channels, root %s\n", joints, ends,
                m.skeleton.channel_count(), m.skeleton.joints.empty() ? "-" : m.skeleton.joints[0].name.c_str());
    std::printf("hands:      %s\n", describe_bvh_hands(m.skeleton).c_str());
    for (auto& w : bvh.warnings) std::printf("warning:    %s\n", w.c_str());
    return 0;
}

// What a take file's own chunks say: metadata, how it stopped, events, recovery.
void print_take_file_info(const TakeFileContents& tf) {
    const TakeMetadata& m = tf.metadata;
    std::printf("recorded:   %s from %s%s%s\n", m.start_time.empty() ? "?" : m.start_time.c_str(), m.source.c_str(),
                m.host.empty() ? "" : " on ", m.host.c_str());
    std::printf("settings:   hand %s, %s\n", m.hand.c_str(),
                m.fps_setting > 0 ? ("fps " + std::to_string(m.fps_setting)).c_str() : "every frame kept");
    if (tf.end)
        std::printf("stopped:    %s (%lld frames from the source, %lld recorded, %lld dropped)\n",
                    tf.end->stop_reason.c_str(), static_cast<long long>(tf.end->frames_from_source),
                    static_cast<long long>(tf.end->frames_recorded), static_cast<long long>(tf.end->frames_dropped));
    std::printf("take file:  %s\n", tf.recovery.summary().c_str());
    if (!tf.events.empty())
        std::printf("events:     %zu (first: %s)\n", tf.events.size(), tf.events.front().text.c_str());
}

// Where the metacarpal bases come from; estimated ones with the figures of
// the first frame with a hand (docs/skeleton.md 6.2).
void print_metacarpals(const FrameStore& st, const TakeInfo& info) {
    if (!info.carpals_estimated) {
        std::printf("metacarpals: from the recording\n");
        return;
    }
    std::printf("metacarpals: estimated (no carpal positions; Buchholz et al. 1992 proportions of the phalanges)");
    for (int f = 0; f < st.frames(); ++f) {
        if (st.hand_count(f) == 0 || !st.hand_has_fingers(f, 0)) continue;
        Vec3 nodes[kHandNodes];
        hand_node_positions(st, f, 0, nodes);
        double mc[4];
        metacarpal_lengths(nodes, mc);
        std::printf("; frame %d, %s hand: hand length %.1f mm, index..pinky metacarpals %.1f, %.1f, %.1f, %.1f mm",
                    f + 1, to_string(st.hand_type(f, 0)), hand_length_from_phalanges(nodes), mc[0], mc[1], mc[2],
                    mc[3]);
        break;
    }
    std::printf("\n");
}

// A recording or take, from its frame store (a take's records are counted
// as they are stored, never decoded into Frames).
int print_frames_info(const std::string& path, const FrameStore& st, const TakeFileContents* take_file) {
    std::size_t with_hands = 0, right = 0, left = 0, two = 0, filled[2] = {0, 0};
    std::set<std::int64_t> ids;
    const int frames = st.frames();
    for (int f = 0; f < frames; ++f) {
        const int n = st.hand_count(f);
        if (n > 0) ++with_hands;
        bool r = false, l = false;
        for (int h = 0; h < n; ++h) {
            const bool is_right = st.hand_type(f, h) == HandType::Right;
            (is_right ? r : l) = true;
            ids.insert(st.hand_id(f, h));
            filled[is_right ? 1 : 0] += st.hand_filled(f, h);
        }
        right += r;
        left += l;
        two += n >= 2;
    }
    const TakeInfo& info = st.info();
    const double dur = st.duration_s();
    std::printf("file:       %s\n", path.c_str());
    std::printf("format:     %s\n", info.format.c_str());
    if (!info.device.empty()) std::printf("device:     %s\n", info.device.c_str());
    std::printf("frames:     %d (%zu with hands)\n", frames, with_hands);
    std::printf("duration:   %.6f s\n", dur);
    std::printf("frame rate: %.3f fps measured", dur > 0 ? (frames - 1) / dur : 0.0);
    if (info.declared_frame_rate > 0) std::printf(", %.3g declared", info.declared_frame_rate);
    std::printf("\n");
    std::printf("hands:      right in %zu frames, left in %zu, both in %zu; %zu hand ids\n", right, left, two,
                ids.size());
    if (filled[0] + filled[1] > 0)
        std::printf(
            "filled:     %zu right-hand and %zu left-hand frames made by gap filling, not measured "
            "(docs/signals.md 4)\n",
            filled[1], filled[0]);
    std::printf("joints:     %d-node hand skeleton per hand (%s)\n", kHandNodes,
                right ? "Leap_Root, RightElbow, RightHand, ..." : "Leap_Root, LeftElbow, LeftHand, ...");
    if (take_file) print_take_file_info(*take_file);
    std::printf("bases:      %s\n", info.bases_reconstructed ? "reconstructed from joint positions (hinge-axis method)"
                                                             : "from the recording");
    std::printf("arm:        %s\n",
                info.arm_estimated ? "estimated (no arm data in the recording)" : "from the recording");
    print_metacarpals(st, info);
    for (auto& w : info.warnings) std::printf("warning:    %s\n", w.c_str());
    return 0;
}

int run_info(const std::string& path) {
    if (file_is_edit(path)) return run_info_edit(path);
    if (file_is_take(path)) {
        TakeFileContents tf;
        auto store = read_take_file_store(path, &tf);
        return print_frames_info(path, *store, &tf);
    }
    LoadedInput in = load_input(path);
    if (in.kind == InputKind::Bvh) return print_bvh_info(path, *in.bvh);
    auto store = FrameStore::from_take(std::move(*in.take));
    return print_frames_info(path, *store, nullptr);
}

}  // namespace

void add_info_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("info", "Print what a recording, take, BVH or edit file holds");
    auto path = std::make_shared<std::string>();
    cmd->add_option("FILE", *path,
                    "Leap recording (.json, .json.lz, JSON lines), take (.take), BVH file or edit (.rmedit)")
        ->required();
    cmd->callback([&run, path] { run = [path] { return run_info(*path); }; });
}

}  // namespace rosemotion::app
