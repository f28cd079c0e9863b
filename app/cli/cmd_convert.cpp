#include "anybody/interpolation_files.hpp"
#include "commands.hpp"
#include "formats/bvh/bvh_export.hpp"
#include "formats/bvh/bvh_hands.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/input.hpp"
#include "signal_args.hpp"

#include "edit/edit_input.hpp"
#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "formats/both_hands.hpp"
#include "formats/c3d/c3d.hpp"
#include "formats/csv/angles_csv.hpp"
#include "formats/gltf/gltf.hpp"
#include "formats/opensim/opensim.hpp"
#include "formats/take/take_file.hpp"
#include "solve/angles.hpp"
#include "solve/metacarpals.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace rosemotion::app {

bool parse_range(const std::string& s, int& first, int& last) {
    auto colon = s.find(':');
    if (colon == std::string::npos) return false;
    auto num = [](const std::string& t, int& out) {
        if (t.empty()) {
            out = 0;
            return true;
        }
        try {
            std::size_t used = 0;
            long v = std::stol(t, &used);
            if (used != t.size() || v < 1 || v > 1000000000) return false;
            out = static_cast<int>(v);
            return true;
        } catch (...) {
            return false;
        }
    };
    if (!num(s.substr(0, colon), first) || !num(s.substr(colon + 1), last)) return false;
    return !(first > 0 && last > 0 && last < first);
}

namespace {

struct ConvertArgs {
    std::string in, out, reference = "first-frame", channels = "rotation", range, hand = "right", to;
    double fps = 0;
    bool reference_given = false;  // --reference on the command line (the default differs for --to anybody)
    bool hand_given = false;       // --hand on the command line (an edit's own setting is the default)
    bool hand_from_edit = false;   // --hand not given: the edit's own setting
    // glTF
    bool skeleton_only = false;
    double unit_scale = 0;  // metres per input length unit; 0: Leap mm, or the BVH guess
    std::string up = "auto";
    std::string arm_estimate = "none";  // without arm data: "none" (not measured) or "identity"
    SignalArgs signals;                 // --resample, --filter, --max-gap (docs/signals.md 5)
};

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The folder for --to anybody: created when missing; exit 2 when OUT is a file.
bool prepare_anybody_dir(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
        print_error(
            "%s exists and is not a folder (--to anybody writes a folder of "
            "interpolation files)",
            dir.c_str());
        return false;
    }
    return true;
}

std::string lower_ext(const std::string& path) {
    std::string e = std::filesystem::path(path).extension().string();
    for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return e;
}

std::string stem_of(const std::string& path) {
    std::string s = std::filesystem::path(path).filename().string();
    for (const char* ext : {".rmedit", ".json.lz", ".json", ".bvh", ".jsonl"})
        if (ends_with(s, ext)) return s.substr(0, s.size() - std::strlen(ext));
    return s;
}

// Writes the glTF file and prints what was written.
int write_gltf_out(const ConvertArgs& a, const Motion& m, GltfOptions& opt, const std::string& what) {
    opt.animation_name = stem_of(a.in);
    GltfExportInfo info;
    try {
        info = write_gltf(a.out, m, opt);
    } catch (const std::invalid_argument& e) {
        throw InputError(a.in, e.what());
    }
    if (info.dropped_frames > 0)
        std::fprintf(stderr, "note: %d frames dropped: their float32 time is not after the previous key's\n",
                     info.dropped_frames);
    std::string files = a.out;
    if (lower_ext(a.out) == ".gltf")
        files += " + " +
                 (std::filesystem::path(a.out).parent_path() / (std::filesystem::path(a.out).stem().string() + ".bin"))
                     .string();
    std::printf("%s: %s -> %s (glTF 2.0: %d joints, %d keys over %.3f s, %d rotation + %d translation channels, ",
                a.in.c_str(), what.c_str(), files.c_str(), info.joints, info.keys,
                info.key_times.empty() ? 0.0 : static_cast<double>(info.key_times.back()), info.rotation_channels,
                info.translation_channels);
    if (info.triangles > 0)
        std::printf("skinned mesh %d vertices, %d triangles; ", info.vertices, info.triangles);
    else
        std::printf("skeleton only; ");
    std::printf("%zu + %zu bytes)\n", info.file_bytes, lower_ext(a.out) == ".gltf" ? info.bin_bytes : std::size_t{0});
    return 0;
}

// --hand on a BVH input: only the 27-node hand of that side can be used;
// never ignored silently (docs/bvh.md 4.5). Throws InputError.
void check_bvh_hand(const ConvertArgs& a, const Skeleton& skeleton) {
    if (a.hand == "both")
        throw InputError(a.in, "--hand both applies to a recording or take (a BVH is written as it is)");
    const HandType side = a.hand == "left" ? HandType::Left : HandType::Right;
    bool all = true;
    for (const std::string& n : hand_node_names(side)) all = all && skeleton.find(n) >= 0;
    if (!all)
        throw InputError(a.in, "--hand " + a.hand + ": not the 27-node " + a.hand +
                                   " hand skeleton; selecting a hand of another skeleton is not supported (see "
                                   "`rosemotion info` for the hands it has)");
}

enum class OutKind { Bvh, Csv, Anybody, Gltf, Trc, Mot, C3d, Take };

// The outputs that hold both hands (issue 13 item 4): for them `--hand both`
// is the default where the recording holds two hands. AnyBody files and
// OpenSim .mot hold one hand (one arm of the AnyBody hand model and of the
// ARMS model).
bool holds_both_hands(OutKind k) {
    return k == OutKind::Csv || k == OutKind::Bvh || k == OutKind::Gltf || k == OutKind::Trc || k == OutKind::C3d;
}

// No --hand (nor an edit's setting) and both sides in the cache: both hands,
// said in a note.
bool default_both(const ConvertArgs& a, OutKind k, const TrackCache& cache) {
    if (a.hand_given || a.hand_from_edit || !holds_both_hands(k)) return false;
    if (cache.rows(HandType::Right) == 0 || cache.rows(HandType::Left) == 0) return false;
    std::fprintf(stderr,
                 "note: the recording holds both hands: both are written (--hand right or --hand left for one)\n");
    return true;
}

// The formats that need uniform time (resampled at the median rate by default).
bool needs_uniform(OutKind k) { return k == OutKind::Trc || k == OutKind::Mot || k == OutKind::C3d; }

// The output format from --to or OUT's extension; nullopt (after the
// message) when neither tells.
std::optional<OutKind> out_kind_of(const ConvertArgs& a) {
    if (a.to == "anybody") return OutKind::Anybody;
    if (a.to == "bvh") return OutKind::Bvh;
    if (a.to == "csv") return OutKind::Csv;
    if (ends_with(a.out, ".bvh")) return OutKind::Bvh;
    if (ends_with(a.out, ".csv")) return OutKind::Csv;
    if (lower_ext(a.out) == ".glb" || lower_ext(a.out) == ".gltf") return OutKind::Gltf;
    if (lower_ext(a.out) == ".trc") return OutKind::Trc;
    if (lower_ext(a.out) == ".mot") return OutKind::Mot;
    if (lower_ext(a.out) == ".c3d") return OutKind::C3d;
    if (lower_ext(a.out) == ".take") return OutKind::Take;
    print_error(
        "cannot tell the output format of %s (use .bvh, .csv, .trc, .mot, .c3d, .take, .glb or .gltf, or --to "
        "bvh|csv|anybody)",
        a.out.c_str());
    return std::nullopt;
}

// --to anybody: the interpolation files into the folder OUT.
// `mapped`: a body BVH's hand as a store (bvh_hand_take), conditioned already.
int convert_to_anybody(const ConvertArgs& a, ReferenceMode mode, int first, int last, std::optional<OpenedEdit>& edit,
                       const std::optional<SignalOptions>& signals,
                       std::shared_ptr<const FrameStore> mapped = nullptr) {
    InterpolationRequest q = interpolation_request(a.in, mode, a.reference_given, a.hand, a.fps, first, last, a.range);
    q.signals = edit || mapped ? std::nullopt : signals;  // an edit's clip is conditioned already (run_convert)
    q.store = std::move(mapped);
    q.arm = a.arm_estimate == "identity" ? ArmEstimate::Identity : ArmEstimate::NotMeasured;
    q.on_note = [](const std::string& n) { std::fprintf(stderr, "%s\n", n.c_str()); };
    if (edit) {
        q.store = edit->store;
        q.source_frames = edit->clip_frames;
        q.list_in = edit->in;
        q.list_out = edit->out;
    }
    InterpolationSet set = make_interpolation_files(q);
    if (!prepare_anybody_dir(a.out)) return 2;
    CreatedDirectories made(a.out);  // removed again when the write fails (a full disk)
    write_files_together(a.out, set.files);
    made.keep();
    std::printf("%s: %d frames (%s reference) -> %s/ (%zu AnyBody interpolation files)\n", a.in.c_str(), set.frames,
                set.reference.c_str(), a.out.c_str(), set.files.size());
    return 0;
}

// A body BVH (not the 27-node hand) whose hand is to be mapped onto the
// 27-node hand (docs/bvh.md 4.7): with --hand, and by default for the outputs
// that need the 27-node hand (AnyBody, .trc, .mot, .c3d, .take).
bool maps_bvh_hand(const ConvertArgs& a, OutKind k, const Skeleton& skeleton) {
    if (is_hand_skeleton(skeleton)) return false;
    return a.hand_given || k == OutKind::Anybody || needs_uniform(k) || k == OutKind::Take;
}

// The mapped hand(s) of a body BVH as a store; notes printed. Throws InputError.
// Without --hand: both hands for the outputs that hold them (.trc, .c3d,
// .take) when both map, else the right one.
std::shared_ptr<const FrameStore> bvh_hand_store(const ConvertArgs& a, const BvhReadResult& bvh, OutKind k) {
    for (auto& w : bvh.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    std::vector<HandType> sides;
    if (a.hand == "both")
        sides = {HandType::Right, HandType::Left};
    else
        sides = {a.hand == "left" ? HandType::Left : HandType::Right};
    if (!a.hand_given) {
        int mappable[2] = {0, 0};  // left, right
        for (const BvhHandChains& c : find_bvh_hands(bvh.motion.skeleton))
            if (c.unmappable.empty() && c.side != 0) mappable[c.side > 0 ? 1 : 0] = 1;
        if ((holds_both_hands(k) || k == OutKind::Take) && mappable[0] && mappable[1]) {
            sides = {HandType::Right, HandType::Left};
            std::fprintf(stderr,
                         "note: both hands of the body map onto the 27-node hand: both are written (--hand "
                         "right or --hand left for one)\n");
        } else {
            std::fprintf(stderr, "note: --hand %s (the default) maps that hand of the body\n", a.hand.c_str());
        }
    }
    try {
        return FrameStore::from_take(bvh_hand_take(bvh.motion, sides, a.in));
    } catch (const InputError& e) {
        throw InputError(a.in, std::string("--hand ") + a.hand + ": " + e.message());
    }
}

// A BVH input: its frames (throttle, range) to BVH, CSV or glTF.
int convert_bvh_input(const ConvertArgs& a, OutKind out_kind, const BvhReadResult& bvh, int first, int last) {
    for (auto& w : bvh.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    if (a.hand_given) check_bvh_hand(a, bvh.motion.skeleton);
    Motion m;
    try {
        m = select_frames(bvh.motion, a.fps, first, last);
    } catch (const std::invalid_argument& e) {
        throw InputError(a.in, e.what());
    }
    if (out_kind == OutKind::Gltf) {
        const UnitGuess g = guess_bvh_frame(bvh.motion);
        GltfOptions opt;
        opt.skeleton_only = a.skeleton_only;
        opt.frame.metres_per_unit = a.unit_scale > 0 ? a.unit_scale : g.metres_per_unit;
        const UpAxis up = a.up == "auto" ? g.up : (a.up == "z" ? UpAxis::Z : UpAxis::Y);
        opt.frame.axes = up_axis_rotation(up);
        if (a.unit_scale > 0)
            std::fprintf(stderr, "note: BVH lengths x %g m (--unit-scale)", a.unit_scale);
        else
            std::fprintf(stderr, "note: BVH lengths taken as %s (guessed: %s; --unit-scale overrides)", g.unit.c_str(),
                         g.reason.c_str());
        std::fprintf(stderr, ", %s up%s\n", to_string(up),
                     a.up == "auto" ? (up == UpAxis::Z ? " (guessed; --up overrides)" : " (--up z for a Z-up file)")
                                    : " (--up)");
        return write_gltf_out(a, m, opt, std::to_string(m.frames) + " frames");
    }
    if (out_kind == OutKind::Bvh)
        write_bvh(a.out, m);
    else
        write_angles_csv(a.out, angles_of(m));
    std::printf("%s: %d frames, %zu joints -> %s\n", a.in.c_str(), m.frames, m.skeleton.joints.size(), a.out.c_str());
    return 0;
}

// .trc / .c3d (markers of every frame) and .mot (the solve's angles) from a
// conditioned, uniform store (docs/opensim.md, docs/c3d.md).
int convert_uniform(const ConvertArgs& a, OutKind out_kind, const std::shared_ptr<const FrameStore>& shared,
                    const SolveOptions& opt) {
    const FrameStore& store = *shared;
    const double rate = store.info().declared_frame_rate;
    auto cache = TrackCache::build(shared);
    if (out_kind == OutKind::Mot) {
        SolveResult r = solve(*cache, all_source_frames(store.frames()), opt);
        int filled = 0;
        for (int sf : r.track.source_frames) {
            const int h = store.find_hand(sf, opt.hand);
            filled += h >= 0 && store.hand_filled(sf, h);
        }
        write_mot(a.out, r, rate, filled);
        std::printf(
            "%s: %d of %d frames solved (%s hand, %s reference, %.3f Hz, %d gap-filled) -> %s (OpenSim "
            "Storage, %zu coordinates)\n",
            a.in.c_str(), r.frames(), store.frames(), to_string(opt.hand), to_string(opt.reference), rate, filled,
            a.out.c_str(), mot_coordinates().size());
        return 0;
    }
    // One hand as --hand says, or both (--hand both, or no --hand and a
    // recording with two hands: the ones that are there).
    std::vector<HandType> sides;
    if (a.hand == "both" || default_both(a, out_kind, *cache)) {
        for (HandType s : {HandType::Right, HandType::Left})
            if (cache->rows(s) > 0) sides.push_back(s);
    } else {
        sides.push_back(opt.hand);
    }
    for (HandType s : sides)
        if (cache->rows(s) == 0) throw InputError(a.in, std::string("no frame has a ") + to_string(s) + " hand");
    if (sides.empty()) throw InputError(a.in, "no frame has a hand");
    const MarkerTable t = marker_table(store, *cache, sides, rate);
    int missing = 0;
    for (std::uint8_t v : t.valid) missing += v == 0;
    try {
        if (out_kind == OutKind::Trc)
            write_trc(a.out, t);
        else
            write_c3d(a.out, t);
    } catch (const std::invalid_argument& e) {
        throw InputError(a.in, e.what());
    }
    std::printf("%s: %d frames at %.3f Hz, %d markers (%d missing values) -> %s (%s, mm)\n", a.in.c_str(), t.frames,
                rate, t.markers(), missing, a.out.c_str(), out_kind == OutKind::Trc ? "OpenSim TRC" : "C3D");
    return 0;
}

// The (conditioned) frames as a take (docs/signals.md 5): a hand's filled
// flag is kept in the record, the conditioning's notes become the take's
// events. Written next to OUT and renamed over it when complete.
int convert_to_take(const ConvertArgs& a, const FrameStore& store) {
    namespace fs = std::filesystem;
    TakeMetadata meta;
    meta.source = "convert " + a.in;
    meta.device = store.info().device.empty() ? store.info().format : store.info().device;
    meta.nominal_rate_hz = store.info().declared_frame_rate;
    meta.writer = "rosemotion " ROSEMOTION_VERSION;
    meta.carpals_estimated = store.info().carpals_estimated;  // docs/skeleton.md 6.2
    const std::string tmp = a.out + ".partial-" + std::to_string(::getpid());
    TakeWriterOptions wo;
    wo.overwrite = true;
    try {
        TakeWriter w(tmp, meta, wo);
        for (const std::string& note : store.info().warnings) w.add_event(TakeEvent{0, note});
        for (int f = 0; f < store.frames(); ++f) w.append(store.frame(f));
        w.close(TakeEnd{"converted", 0, store.frames(), store.frames(), 0, 0, meta.device});
        fs::rename(tmp, a.out);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        print_error("%s: %s", a.out.c_str(), e.what());
        return 1;
    }
    std::printf("%s: %d frames -> %s (rosemotion take)\n", a.in.c_str(), store.frames(), a.out.c_str());
    return 0;
}

// --hand both to CSV (format_angles_csv of SideAngles), BVH or glTF
// (merge_hand_motions: one hierarchy, a missing hand holds its last pose);
// formats/both_hands.hpp, as the editor's export panel.
int convert_both(const ConvertArgs& a, OutKind out_kind, const TrackCache& cache, const std::vector<int>& frames,
                 const SolveOptions& opt) {
    const BothHands both = solve_both_hands(cache, frames, opt, a.in);
    if (out_kind == OutKind::Csv) {
        write_angles_csv(a.out, both_hands_angles(both, a.arm_estimate == "identity" ? ArmEstimate::Identity
                                                                                     : ArmEstimate::NotMeasured));
    } else {
        const BvhChannels channels = a.channels == "position" ? BvhChannels::Position : BvhChannels::Rotation;
        BothHandsMotion m = both_hands_motion(both, channels);
        for (const std::string& n : m.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
        if (out_kind == OutKind::Gltf) {
            GltfOptions g;
            g.skeleton_only = a.skeleton_only;
            g.frame = leap_gltf_frame();
            if (a.unit_scale > 0) g.frame.metres_per_unit = a.unit_scale;
            g.times_s = std::move(m.times_s);
            g.notes = m.notes;
            if (both.sides.front().track.carpals_estimated) g.notes.push_back(kCarpalsEstimatedNote);
            return write_gltf_out(a, m.motion, g, "both hands (" + both.accepted + " frames accepted)");
        }
        write_bvh(a.out, m.motion);
    }
    std::printf("%s: both hands (%s frames accepted, %s reference) -> %s\n", a.in.c_str(), both.accepted.c_str(),
                to_string(opt.reference), a.out.c_str());
    return 0;
}

// A recording, take or edit: the store's frames solved, then BVH, CSV or glTF.
int convert_frames(const ConvertArgs& a, OutKind out_kind, std::shared_ptr<const FrameStore> store,
                   std::vector<int> frames, const SolveOptions& opt, bool conditioned = false) {
    for (auto& w : store->info().warnings) std::fprintf(stderr, "note: %s\n", w.c_str());
    if (needs_uniform(out_kind)) return convert_uniform(a, out_kind, store, opt);
    if (out_kind == OutKind::Take) return convert_to_take(a, *store);
    // Per source frame: the solved hand was gap-filled (the CSV's `filled`
    // column, docs/signals.md 4), kept when the store was conditioned.
    std::vector<std::uint8_t> filled_of_frame;
    if (conditioned)
        for (int f = 0; f < store->frames(); ++f) {
            const int h = store->find_hand(f, opt.hand);
            filled_of_frame.push_back(h >= 0 && store->hand_filled(f, h) ? 1 : 0);
        }
    // Peak memory (goal: <= 300 MB for a 10-minute 120 Hz take to BVH): a
    // take's float store is referenced by the cache (no second copy of the
    // nodes), a recording's double store is released once its cache is
    // built; the BVH is streamed from the solve (no Motion, no whole text);
    // a CSV's table replaces the solve before its text is built.
    auto cache = TrackCache::build(store);
    if (frames.empty()) frames = all_source_frames(store->frames());
    store.reset();  // the cache holds what the solve and the exporters need
    if (a.hand == "both" || default_both(a, out_kind, *cache)) return convert_both(a, out_kind, *cache, frames, opt);
    SolveResult r = solve(*cache, frames, opt);
    // Frames in the exported part: the in/out positions of an edit's clip.
    const std::size_t source_frames = static_cast<std::size_t>(
        (opt.list_out < 0 ? static_cast<int>(frames.size()) - 1 : opt.list_out) - opt.list_in + 1);
    const BvhChannels channels = a.channels == "position" ? BvhChannels::Position : BvhChannels::Rotation;
    if (out_kind == OutKind::Gltf) {
        if (a.up != "auto") std::fprintf(stderr, "note: --up does not apply to a recording (Leap frame: +Y up)\n");
        GltfOptions g;
        g.skeleton_only = a.skeleton_only;
        g.frame = leap_gltf_frame();
        if (a.unit_scale > 0) g.frame.metres_per_unit = a.unit_scale;
        g.times_s = r.times_s;
        if (r.track.carpals_estimated) g.notes.push_back(kCarpalsEstimatedNote);
        const Motion m = to_motion(r, channels);
        char what[160];
        std::snprintf(what, sizeof what, "%d of %zu frames accepted (%s hand, %s reference, Leap mm -> x %g m)",
                      r.frames(), source_frames, to_string(opt.hand), to_string(opt.reference),
                      g.frame.metres_per_unit);
        return write_gltf_out(a, m, g, what);
    }
    const int accepted = r.frames();
    const double fps = r.fps;
    if (out_kind == OutKind::Bvh) {
        write_solved_bvh(a.out, r, channels);  // streamed: values and text a block of frames at a time
    } else {
        JointAngles angles =
            angles_of(r, a.arm_estimate == "identity" ? ArmEstimate::Identity : ArmEstimate::NotMeasured);
        if (conditioned)
            for (int sf : r.track.source_frames) angles.filled.push_back(filled_of_frame[static_cast<std::size_t>(sf)]);
        r = SolveResult{};
        cache.reset();
        write_angles_csv(a.out, angles);
    }
    std::printf("%s: %d of %zu frames accepted (%s hand, %s reference, %.3f fps) -> %s\n", a.in.c_str(), accepted,
                source_frames, to_string(opt.hand), to_string(opt.reference), fps, a.out.c_str());
    return 0;
}

// An edit's current clip as a store of its own: its frames in clip order
// (records copied as they are), so that the signal options and .take
// output apply to what the clip shows; the edit's clip_frames / in / out
// then index that store. False (after the message) when the clip's times
// do not increase (a clip that plays frames out of their order in time).
bool clip_as_store(const ConvertArgs& a, OpenedEdit& e) {
    const FrameStore& src = *e.store;
    const bool is_float = src.precision() == FrameStore::Precision::Float;
    FrameStore::Builder b(is_float ? FrameStore::Precision::Float : FrameStore::Precision::Double);
    b.set_info(src.info());
    std::int64_t last = 0;
    for (std::size_t i = 0; i < e.clip_frames.size(); ++i) {
        const int f = e.clip_frames[i];
        if (i > 0 && src.timestamp_us(f) <= last) {
            print_error(
                "%s: the clip plays source frame %d (%.6f s) after a later one; --resample, --filter, --max-gap, "
                ".trc/.mot/.c3d and .take output need the clip's frames in time order",
                a.in.c_str(), f + 1, (src.timestamp_us(f) - src.timestamp_us(0)) * 1e-6);
            return false;
        }
        last = src.timestamp_us(f);
        copy_store_frame(src, f, b);
    }
    e.store = b.finish();
    for (std::size_t i = 0; i < e.clip_frames.size(); ++i) e.clip_frames[i] = static_cast<int>(i);
    return true;
}

// Frames in..out of an edit whose clip is a store of its own (clip_as_store).
std::shared_ptr<const FrameStore> in_out_part(const OpenedEdit& e) {
    const FrameStore& src = *e.store;
    if (e.in == 0 && (e.out < 0 || e.out == src.frames() - 1)) return e.store;
    const bool is_float = src.precision() == FrameStore::Precision::Float;
    FrameStore::Builder b(is_float ? FrameStore::Precision::Float : FrameStore::Precision::Double);
    b.set_info(src.info());
    for (int f = e.in; f <= e.out; ++f) copy_store_frame(src, f, b);
    return b.finish();
}

// The in/out range of a conditioned clip: the output frames from the in
// frame's time to the out frame's.
void map_in_out(const FrameStore& s, std::int64_t t_in, std::int64_t t_out, OpenedEdit& e) {
    e.clip_frames = all_source_frames(s.frames());
    e.in = 0;
    e.out = s.frames() - 1;
    while (e.in + 1 < s.frames() && s.timestamp_us(e.in) < t_in) ++e.in;
    while (e.out > e.in && s.timestamp_us(e.out) > t_out) --e.out;
}

// Over 100 lines: every output kind's option checks and its path (signals,
// edits, uniform formats, both hands), in the order the errors name them.
int run_convert(ConvertArgs a) {
    std::optional<LoadedInput> loaded;  // the input, when read before its path was chosen
    const std::optional<OutKind> kind = out_kind_of(a);
    if (!kind) return 2;
    const OutKind out_kind = *kind;
    std::optional<SignalOptions> signals;
    if (!signal_options(a.signals, needs_uniform(out_kind), signals)) return 2;
    if (needs_uniform(out_kind) && (a.fps > 0 || !a.range.empty()) && out_kind != OutKind::Mot) {
        print_error(
            "--fps and --range do not apply to .trc or .c3d output (every frame at a uniform rate; use "
            "--resample HZ)");
        return 2;
    }
    if (out_kind != OutKind::Gltf && (a.skeleton_only || a.unit_scale > 0 || a.up != "auto")) {
        print_error("--skeleton-only, --unit-scale and --up apply to glTF output (.glb or .gltf) only");
        return 2;
    }
    // An edit (.rmedit): its source, its current clip's in/out frames and its
    // settings (reference, hand), which --reference and --hand override.
    std::optional<OpenedEdit> edit;
    if (file_is_edit(a.in)) {
        edit = open_edit_input(a.in);
        for (auto& w : edit->file->warnings()) std::fprintf(stderr, "%s\n", w.c_str());
        const EditSettings& s = edit->session().state().settings;
        if (!a.hand_given) {
            a.hand = s.hand == HandType::Left ? "left" : "right";
            a.hand_from_edit = true;
        }
        if (!a.reference_given && !(out_kind == OutKind::Anybody && s.reference == ReferenceMode::FirstFrame))
            a.reference = to_string(s.reference);
    }
    // --hand both: CSV, BVH, glTF, .trc and .c3d hold both hands; AnyBody and .mot one.
    // (A .take keeps every hand of its frames.)
    if (a.hand == "both" && (out_kind == OutKind::Anybody || out_kind == OutKind::Mot)) {
        print_error("--hand both: %s; use --hand right or --hand left",
                    out_kind == OutKind::Anybody
                        ? "AnyBody interpolation files hold one hand (the AnyBody hand model is one arm)"
                        : "an OpenSim .mot holds one hand (the coordinates of the ARMS wrist and hand model, one arm)");
        return 2;
    }
    if (out_kind == OutKind::Anybody && !a.reference_given && !edit) a.reference = "anybody-horizontal";
    if (out_kind == OutKind::Anybody && !a.reference_given && edit && a.reference == "first-frame")
        a.reference = "anybody-horizontal";
    int first = 0, last = 0;
    if (!a.range.empty() && !parse_range(a.range, first, last)) {
        print_error("--range %s: expected A:B with 1 <= A <= B", a.range.c_str());
        return 2;
    }
    auto mode = parse_reference_mode(a.reference);
    if (!mode) {
        print_error(
            "--reference %s: expected first-frame, anybody-horizontal or "
            "anybody-vertical",
            a.reference.c_str());
        return 2;
    }
    if ((signals || out_kind == OutKind::Take) && edit) {
        // The clip as a take of its own (its frames in clip order), then
        // conditioned like any take; the in/out range maps by time.
        if (!clip_as_store(a, *edit)) return 2;
        if (signals) {
            const std::int64_t t_in = edit->store->timestamp_us(edit->in), t_out = edit->store->timestamp_us(edit->out);
            edit->store = apply_signals(edit->store, *signals);
            map_in_out(*edit->store, t_in, t_out, *edit);
        }
        if (needs_uniform(out_kind) || out_kind == OutKind::Take) {
            // These formats hold every frame of what they are given: the
            // in/out part of the clip.
            SolveOptions uopt;
            uopt.reference = *mode;
            uopt.hand = a.hand == "left" ? HandType::Left : HandType::Right;
            return convert_frames(a, out_kind, in_out_part(*edit), {}, uopt, signals.has_value());
        }
    }
    // A body BVH's hand mapped onto the 27-node hand: from here on a recording.
    std::shared_ptr<const FrameStore> store;
    if (!edit && !file_is_take(a.in) && sniff_input(read_head(a.in, 4096), a.in) == InputKind::Bvh) {
        std::optional<LoadedInput> in = load_input(a.in);
        if (in->kind == InputKind::Bvh && maps_bvh_hand(a, out_kind, in->bvh->motion.skeleton)) {
            store = bvh_hand_store(a, *in->bvh, out_kind);
            if (signals) store = apply_signals(store, *signals);
            if (out_kind == OutKind::Anybody)
                return convert_to_anybody(a, *mode, first, last, edit, signals, std::move(store));
        } else if (out_kind != OutKind::Anybody) {
            loaded = std::move(in);
        }
    }
    if (out_kind == OutKind::Anybody) return convert_to_anybody(a, *mode, first, last, edit, signals);
    SolveOptions opt;
    opt.reference = *mode;
    opt.hand = a.hand == "left" ? HandType::Left : HandType::Right;
    opt.fps = a.fps;
    opt.range_first = first;
    opt.range_last = last;
    // A .take goes straight into a FrameStore (its records are not decoded
    // into Frames); an edit gives its store and frame list; other inputs are
    // loaded as before.
    if (edit) {
        store = edit->store;
        std::vector<int> frames = std::move(edit->clip_frames);
        opt.list_in = edit->in;
        opt.list_out = edit->out;
        edit.reset();  // the store and the frame list are all the export needs
        return convert_frames(a, out_kind, std::move(store), std::move(frames), opt, signals.has_value());
    }
    if (store) return convert_frames(a, out_kind, std::move(store), {}, opt, signals.has_value());
    if (file_is_take(a.in)) {
        store = read_frame_store(a.in);
    } else {
        LoadedInput in = loaded ? std::move(*loaded) : load_input(a.in);
        if (in.kind == InputKind::Bvh) {
            if (signals) {
                print_error(
                    "%s: --resample, --filter and --max-gap need a recording or take (a BVH holds angles, not "
                    "the tracked hand; --hand left|right maps a body BVH's hand with finger joints onto the "
                    "27-node hand)",
                    a.in.c_str());
                return 2;
            }
            return convert_bvh_input(a, out_kind, *in.bvh, first, last);
        }
        store = FrameStore::from_take(std::move(*in.take));
    }
    if (signals) store = apply_signals(store, *signals);
    return convert_frames(a, out_kind, std::move(store), {}, opt, signals.has_value());
}

}  // namespace

void add_convert_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("convert",
                                   "Convert a recording or BVH file to BVH, a CSV angle table, glTF 2.0 "
                                   "(.glb / .gltf) or AnyBody interpolation files");
    auto a = std::make_shared<ConvertArgs>();
    cmd->add_option("IN", a->in,
                    "Leap recording (.json, .json.lz, JSON lines), take (.take), BVH file or edit (.rmedit: "
                    "its current clip's in/out range)")
        ->required();
    cmd->add_option("OUT", a->out,
                    "output file (the extension picks the format: .bvh, .csv, .glb, or .gltf with a "
                    ".bin of the same stem beside it, .trc OpenSim markers, .mot OpenSim coordinates, .c3d points, "
                    ".take the (conditioned) frames) "
                    "or, with --to anybody, a folder")
        ->required();
    cmd->add_option("--to", a->to,
                    "output format: bvh, csv or anybody (Finger1..5, Wrist, Elbow, TimeSeries and "
                    "FingerLength .any files into the folder OUT)")
        ->check(CLI::IsMember({"bvh", "csv", "anybody"}));
    auto* reference = cmd->add_option("--reference", a->reference,
                                      "reference pose for the angles (default for --to anybody: anybody-horizontal)")
                          ->check(CLI::IsMember({"first-frame", "anybody-horizontal", "anybody-vertical"}))
                          ->capture_default_str();
    cmd->add_option("--channels", a->channels,
                    "channels of a recording's BVH or glTF: rotation (root 6, joints 3) or "
                    "position (6 everywhere; glTF: a translation channel on every joint)")
        ->check(CLI::IsMember({"rotation", "position"}))
        ->capture_default_str();
    cmd->add_option("--fps", a->fps,
                    "frame-rate limit: keep a frame when it is more than 1/F s after the last kept one")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--range", a->range, "keep accepted frames A..B (1-based, inclusive)");
    cmd->add_option("--arm-estimate", a->arm_estimate,
                    "without arm data (old recordings): none (the CSV leaves the elbow and wrist angles empty, the "
                    "AnyBody Wrist/Elbow files hold the neutral posture) or identity (the original program's "
                    "identity-arm estimate)")
        ->check(CLI::IsMember({"none", "identity"}))
        ->capture_default_str();
    auto* hand = cmd->add_option("--hand", a->hand,
                                 "which hand to solve; by default both where the recording holds two hands and the "
                                 "output can hold them (CSV, BVH, glTF, .trc, .c3d), else right (an edit: its own "
                                 "setting); AnyBody and .mot hold one hand. A body BVH: the hand mapped onto the "
                                 "27-node hand")
                     ->check(CLI::IsMember({"right", "left", "both"}));  // the default depends on the input
    cmd->add_flag("--skeleton-only", a->skeleton_only,
                  "glTF: joints and animation only, without the generated skinned "
                  "tube mesh (one tapered capsule per bone)");
    cmd->add_option("--unit-scale", a->unit_scale,
                    "glTF: metres per input length unit (default: 0.001 for a Leap "
                    "recording; for a BVH a guess from its size and joint names, which "
                    "convert prints: mm, cm, inch, CMU unit or m)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--up", a->up,
                    "glTF: up axis of a BVH input; glTF is +Y up, a Z-up file is turned -90 deg about X "
                    "(auto: Y unless a body's head lies along +Z)")
        ->check(CLI::IsMember({"auto", "y", "z"}))
        ->capture_default_str();
    add_signal_options(cmd, a->signals);
    cmd->callback([&run, a, reference, hand] {
        a->reference_given = reference->count() > 0;
        a->hand_given = hand->count() > 0;
        run = [a] { return run_convert(*a); };
    });
}

}  // namespace rosemotion::app
