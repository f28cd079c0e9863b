#include "commands.hpp"
#include "input.hpp"
#include "interpolation.hpp"

#include "rosemotion/angles.hpp"
#include "rosemotion/anyscript.hpp"
#include "rosemotion/error.hpp"
#include "rosemotion/hand_skeleton.hpp"

#include <cstdio>
#include <filesystem>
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
    bool reference_given = false;   // --reference on the command line (the default differs for --to anybody)
};

bool ends_with(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The folder for --to anybody: created when missing; exit 2 when OUT is a file.
bool prepare_anybody_dir(const std::string& dir) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec)) {
        std::fprintf(stderr, "rosemotion convert: %s exists and is not a folder (--to anybody writes a folder of "
                             "interpolation files)\n", dir.c_str());
        return false;
    }
    fs::create_directories(dir);
    return true;
}

int run_convert(ConvertArgs a) {
    enum { Bvh, Csv, Anybody } out_kind;
    if (a.to == "anybody")
        out_kind = Anybody;
    else if (a.to == "bvh")
        out_kind = Bvh;
    else if (a.to == "csv")
        out_kind = Csv;
    else if (ends_with(a.out, ".bvh"))
        out_kind = Bvh;
    else if (ends_with(a.out, ".csv"))
        out_kind = Csv;
    else {
        std::fprintf(stderr, "rosemotion convert: cannot tell the output format of %s (use .bvh or .csv, or "
                             "--to bvh|csv|anybody)\n", a.out.c_str());
        return 2;
    }
    if (out_kind == Anybody && !a.reference_given) a.reference = "anybody-horizontal";
    int first = 0, last = 0;
    if (!a.range.empty() && !parse_range(a.range, first, last)) {
        std::fprintf(stderr, "rosemotion convert: --range %s: expected A:B with 1 <= A <= B\n", a.range.c_str());
        return 2;
    }
    auto mode = parse_reference_mode(a.reference);
    if (!mode) {
        std::fprintf(stderr, "rosemotion convert: --reference %s: expected first-frame, anybody-horizontal or "
                             "anybody-vertical\n", a.reference.c_str());
        return 2;
    }
    if (out_kind == Anybody) {
        InterpolationRequest q;
        q.in = a.in;
        q.reference = *mode;
        q.reference_given = a.reference_given;
        q.hand = a.hand == "left" ? HandType::Left : HandType::Right;
        q.fps = a.fps;
        q.first = first;
        q.last = last;
        q.range_text = a.range;
        InterpolationSet set = make_interpolation_files(q);
        if (!prepare_anybody_dir(a.out)) return 2;
        write_files_together(a.out, set.files);
        std::printf("%s: %d frames (%s reference) -> %s/ (%zu AnyBody interpolation files)\n", a.in.c_str(),
                    set.frames, set.reference.c_str(), a.out.c_str(), set.files.size());
        return 0;
    }
    LoadedInput in = load_input(a.in);
    if (in.kind == InputKind::Bvh) {
        for (auto& w : in.bvh->warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
        Motion m;
        try {
            m = select_frames(in.bvh->motion, a.fps, first, last);
        } catch (const std::invalid_argument& e) {
            throw InputError(a.in, e.what());
        }
        if (out_kind == Bvh)
            write_bvh(a.out, m);
        else
            write_angles_csv(a.out, angles_of(m));
        std::printf("%s: %d frames, %zu joints -> %s\n", a.in.c_str(), m.frames, m.skeleton.joints.size(),
                    a.out.c_str());
        return 0;
    }
    const Take& take = *in.take;
    for (auto& w : take.info.warnings) std::fprintf(stderr, "note: %s\n", w.c_str());
    SolveOptions opt;
    opt.reference = *mode;
    opt.hand = a.hand == "left" ? HandType::Left : HandType::Right;
    opt.fps = a.fps;
    opt.range_first = first;
    opt.range_last = last;
    SolveResult r = solve(take, opt);
    if (out_kind == Bvh)
        write_bvh(a.out, to_motion(r, a.channels == "position" ? BvhChannels::Position : BvhChannels::Rotation));
    else
        write_angles_csv(a.out, angles_of(r));
    std::printf("%s: %d of %zu frames accepted (%s hand, %s reference, %.3f fps) -> %s\n", a.in.c_str(), r.frames(),
                take.frames.size(), to_string(opt.hand), to_string(opt.reference), r.fps, a.out.c_str());
    return 0;
}

}  // namespace

void add_convert_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("convert", "Convert a recording or BVH file to BVH, a CSV angle table or AnyBody "
                                              "interpolation files");
    auto a = std::make_shared<ConvertArgs>();
    cmd->add_option("IN", a->in, "Leap recording (.json, .json.lz, JSON lines) or BVH file")->required();
    cmd->add_option("OUT", a->out, "output file (the extension picks the format: .bvh or .csv) or, with --to anybody, "
                                   "a folder")->required();
    cmd->add_option("--to", a->to, "output format: bvh, csv or anybody (Finger1..5, Wrist, Elbow, TimeSeries and "
                                   "FingerLength .any files into the folder OUT)")
        ->check(CLI::IsMember({"bvh", "csv", "anybody"}));
    auto* reference = cmd->add_option("--reference", a->reference,
                                      "reference pose for the angles (default for --to anybody: anybody-horizontal)")
        ->check(CLI::IsMember({"first-frame", "anybody-horizontal", "anybody-vertical"}))
        ->capture_default_str();
    cmd->add_option("--channels", a->channels, "BVH channels: rotation (root 6, joints 3) or position (6 everywhere)")
        ->check(CLI::IsMember({"rotation", "position"}))
        ->capture_default_str();
    cmd->add_option("--fps", a->fps, "frame-rate limit: keep a frame when it is more than 1/F s after the last kept one")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--range", a->range, "keep accepted frames A..B (1-based, inclusive)");
    cmd->add_option("--hand", a->hand, "which hand to solve")->check(CLI::IsMember({"right", "left"}))->capture_default_str();
    cmd->callback([&run, a, reference] {
        a->reference_given = reference->count() > 0;
        run = [a] { return run_convert(*a); };
    });
}

}  // namespace rosemotion::app
