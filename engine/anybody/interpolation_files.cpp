#include "anybody/interpolation_files.hpp"

#include "formats/bvh/bvh_hands.hpp"
#include "formats/gltf/gltf.hpp"
#include "formats/input.hpp"
#include "formats/take/take_file.hpp"

#include "formats/csv/angles_csv.hpp"
#include "solve/angles.hpp"
#include "util/error.hpp"

#include <cstdio>
#include <stdexcept>

namespace rosemotion {

namespace {

std::string range_note(const InterpolationRequest& q) {
    std::string n;
    if (!q.range_text.empty()) n = "frame range " + q.range_text + " (1-based, inclusive)";
    if (q.fps > 0) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "frame-rate limit %g fps", q.fps);
        n += (n.empty() ? "" : ", ") + std::string(buf);
    }
    return n;
}

std::vector<NamedText> format_or_input_error(const std::string& in, const JointAngles& angles, const Skeleton& skeleton,
                                             const InterpolationHeader& header) {
    try {
        return format_interpolation_files(angles, skeleton, header);
    } catch (const std::invalid_argument& e) {
        throw InputError(in, e.what());
    }
}

}  // namespace

InterpolationRequest interpolation_request(const std::string& in, ReferenceMode reference, bool reference_given,
                                           const std::string& hand, double fps, int first, int last,
                                           const std::string& range_text) {
    InterpolationRequest q;
    q.in = in;
    q.reference = reference;
    q.reference_given = reference_given;
    q.hand = hand == "left" ? HandType::Left : HandType::Right;
    q.fps = fps;
    q.first = first;
    q.last = last;
    q.range_text = range_text;
    return q;
}

namespace {
// The solve of a take, a recording or an edit's clip, and the header notes it needs.
struct SolvedInput {
    SolveResult result;
    TakeInfo info;
    std::size_t source_frames = 0;
};
SolvedInput solve_input(const InterpolationRequest& q, std::shared_ptr<const FrameStore> store) {
    SolveOptions opt;
    opt.reference = q.reference;
    opt.hand = q.hand;
    opt.fps = q.fps;
    opt.range_first = q.first;
    opt.range_last = q.last;
    opt.list_in = q.list_in;
    opt.list_out = q.list_out;
    const bool clip = store == q.store;  // the caller's store: its frame list and maybe its cache
    std::vector<int> frames = clip ? q.source_frames : std::vector<int>{};
    if (frames.empty()) frames = all_source_frames(store->frames());
    std::shared_ptr<const TrackCache> cache = clip && q.cache ? q.cache : TrackCache::build(store);
    SolvedInput s;
    s.info = store->info();
    s.source_frames =
        static_cast<std::size_t>((q.list_out < 0 ? static_cast<int>(frames.size()) - 1 : q.list_out) - q.list_in + 1);
    s.result = solve(*cache, frames, opt);
    return s;
}

// A BVH input: its stored angles (throttle, range), lengths from the BVH.
InterpolationSet bvh_interpolation_files(const InterpolationRequest& q, const BvhReadResult& bvh,
                                         InterpolationHeader& h) {
    for (auto& w : bvh.warnings)
        if (q.on_note) q.on_note("warning: " + w);
    Motion m;
    try {
        m = select_frames(bvh.motion, q.fps, q.first, q.last);
    } catch (const std::invalid_argument& e) {
        throw InputError(q.in, e.what());
    }
    if (q.reference_given && q.on_note)
        q.on_note("note: --reference does not apply to a BVH input: its stored angles are used");
    h.reference = "angles as stored in the BVH channels";
    bool position_mode = false;
    for (auto& j : m.skeleton.joints)
        for (Channel c : j.channels) position_mode = position_mode || (j.parent >= 0 && !is_rotation(c));
    h.notes.push_back(position_mode ? "position-mode BVH: lengths from the bone vectors of the first kept frame"
                                    : "lengths from the BVH's rest offsets (OFFSET)");
    InterpolationSet set;
    set.files = format_or_input_error(q.in, angles_of(m), hand_rest_skeleton(m, q.in, 0), h);
    set.frames = m.frames;
    set.reference = h.reference;
    set.summary = std::to_string(m.frames) + " frames of the BVH";
    return set;
}

}  // namespace

InterpolationSet make_interpolation_files(const InterpolationRequest& q) {
    InterpolationHeader h;
    h.source = q.in;
    std::string rn = range_note(q);
    if (!rn.empty()) h.notes.push_back(rn);
    // A take goes straight into a float store; a recording through its reader.
    std::shared_ptr<const FrameStore> store = q.store;
    if (!store && file_is_take(q.in)) store = read_take_file_store(q.in);
    if (!store) {
        LoadedInput in = load_input(q.in);
        if (in.kind == InputKind::Bvh && is_hand_skeleton(in.bvh->motion.skeleton)) {
            if (q.signals)
                throw InputError(q.in, "--resample, --filter and --max-gap need a recording or take (not a BVH)");
            return bvh_interpolation_files(q, *in.bvh, h);
        }
        if (in.kind == InputKind::Bvh) {  // a body: its hand mapped onto the 27-node hand (docs/bvh.md 4.7)
            for (auto& w : in.bvh->warnings)
                if (q.on_note) q.on_note("warning: " + w);
            store = FrameStore::from_take(bvh_hand_take(in.bvh->motion, {q.hand}, q.in));
        } else {
            store = FrameStore::from_take(std::move(*in.take));
        }
    }
    if (q.signals) {  // docs/signals.md 5: a recording or take, conditioned (not an edit's clip)
        if (q.store) throw InputError(q.in, "--resample, --filter and --max-gap are not available for an edit yet");
        store = condition_store(store, *q.signals);
    }
    const SolvedInput solved = solve_input(q, std::move(store));
    const SolveResult& r = solved.result;
    if (q.on_note)
        for (auto& w : solved.info.warnings) q.on_note("note: " + w);
    h.reference = to_string(q.reference);
    // A body BVH's hand mapped onto the 27-node hand (formats/bvh/bvh_hands.hpp).
    if (solved.info.format.rfind("BVH body skeleton", 0) == 0) h.notes.push_back(solved.info.format);
    add_solve_notes(h, r.track.arm_estimated, q.arm, solved.info.bases_reconstructed, r.track.carpals_estimated);
    InterpolationSet set;
    set.files = format_or_input_error(q.in, angles_of(r, q.arm), r.skeleton, h);
    set.frames = r.frames();
    set.reference = h.reference;
    char buf[160];
    std::snprintf(buf, sizeof buf, "%d of %zu frames accepted (%s hand, %.3f fps)", r.frames(), solved.source_frames,
                  to_string(q.hand), r.fps);
    set.summary = buf;
    return set;
}

}  // namespace rosemotion
