#include "editor/export_panel.hpp"

#include "anybody/interpolation_files.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "formats/both_hands.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/csv/angles_csv.hpp"
#include "formats/gltf/gltf.hpp"
#include "formats/take/take_file.hpp"
#include "render/scene_builder.hpp"
#include "signal/conditioning.hpp"
#include "solve/angles.hpp"
#include "solve/metacarpals.hpp"
#include "solve/track_cache.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"
#include "util/process.hpp"

#include <imgui.h>

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace rosemotion::editor {

namespace {

std::string stem_of(const std::string& path) {
    std::string s = std::filesystem::path(path).filename().string();
    for (const char* ext : {".json.lz", ".json", ".bvh", ".jsonl"}) {
        const std::size_t n = std::strlen(ext);
        if (s.size() >= n && s.compare(s.size() - n, n, ext) == 0) return s.substr(0, s.size() - n);
    }
    return s;
}

// The frames of the range as a new take: written in place by TakeWriter
// (its chunked format) under a temporary name beside the target, renamed
// into place only when complete; a failure or cancel removes it.
void write_take_range(const AngleModel& model, const ExportRequest& q, const std::atomic<bool>& cancel,
                      std::atomic<float>& progress) {
    namespace fs = std::filesystem;
    const FrameStore& store = *model.store();
    const fs::path out = fs::absolute(q.out);
    const fs::path tmp =
        out.parent_path() / ("." + out.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-take00");
    TakeMetadata meta;
    meta.source = "edit:" + model.path();
    meta.device = store.info().device;
    meta.carpals_estimated = store.info().carpals_estimated;  // docs/skeleton.md 6.2
    meta.writer = "rosemotion " ROSEMOTION_VERSION;
    meta.start_unix_us = unix_time_us();
    meta.start_time = iso8601_utc(meta.start_unix_us);
    TakeWriterOptions wo;
    wo.overwrite = true;
    wo.sync_period_ms = 60000;
    try {
        TakeWriter w(tmp.string(), meta, wo);
        const std::size_t n = q.source_frames.size();
        for (std::size_t i = 0; i < n; ++i) {
            w.append(store.frame(q.source_frames[i]));
            if ((i & 1023) == 0) {
                progress = 0.05f + 0.9f * static_cast<float>(i) / static_cast<float>(std::max<std::size_t>(1, n));
                if (cancel) break;
            }
        }
        TakeEnd end;
        end.stop_reason = cancel ? "cancelled" : "saved from the editor";
        end.end_unix_us = unix_time_us();
        end.frames_from_source = end.frames_recorded = static_cast<std::int64_t>(n);
        w.close(end);
        if (cancel) {
            fs::remove(tmp);
            return;
        }
        fs::rename(tmp, out);
    } catch (const std::exception& e) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw std::runtime_error(q.out + ": " + e.what());
    }
}

// The `rosemotion` executable for Report and Compare (ExportRequest::cli).
std::string rosemotion_cli(const ExportRequest& q) {
    namespace fs = std::filesystem;
    if (!q.cli.empty()) return q.cli;
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    if (!ec && self.filename() == "rosemotion") return self.string();
    if (!ec && fs::exists(self.parent_path() / "rosemotion")) return (self.parent_path() / "rosemotion").string();
    return "rosemotion";
}

// Report and Compare: the command line's own command as a child process, so
// its headless GL context and its memory are its own; Cancel stops it (its
// output is written atomically, so nothing is left). A failure is thrown with
// the command's own error line.
void run_tool_export(const AngleModel& model, const ExportRequest& q, const std::atomic<bool>& cancel,
                     std::atomic<float>& progress) {
    std::vector<std::string> argv = {rosemotion_cli(q)};
    if (q.format == ExportFormat::Report) {
        argv.insert(argv.end(), {"report", model.path(), "--out", q.out, "--quiet", "--hand",
                                 q.options.hand == HandType::Left ? "left" : "right"});
        if (!q.source_frames.empty()) {
            const int a = q.source_frames.front(), b = q.source_frames.back();
            if (b - a + 1 != static_cast<int>(q.source_frames.size()))
                throw std::runtime_error(q.out +
                                         ": the report covers a contiguous part of the source; the in/out range "
                                         "spans a cut (set in/out inside one segment, or save the edit and run "
                                         "rosemotion report on it)");
            argv.insert(argv.end(), {"--range", std::to_string(a + 1) + ":" + std::to_string(b + 1)});
        }
        if (!q.compare_ref.empty()) argv.insert(argv.end(), {"--compare", q.compare_ref, "--joint", q.compare_joint});
    } else {
        if (q.compare_ref.empty()) throw std::runtime_error("no reference to compare with (Reference field)");
        argv.insert(argv.end(),
                    {"compare", model.path(), q.compare_ref, "--joint", q.compare_joint, "--out", q.out, "--quiet"});
    }
    ProcessOptions po;
    po.argv = argv;
    po.merge_stderr = true;
    Process p;
    if (!p.start(po)) throw std::runtime_error(argv[0] + ": " + p.result().start_error);
    for (double t = 0; !p.wait_for(0.1); t += 0.1) {
        if (cancel) p.cancel();
        progress = 0.05f + 0.9f * static_cast<float>(1.0 - 1.0 / (1.0 + t / 4.0));  // no end known: approach 95 %
    }
    const ProcessResult r = p.result();
    if (r.cancelled) return;
    if (r.exit_code != 0) {
        std::string last;
        for (const OutputLine& l : p.take_lines())
            if (!l.text.empty()) last = l.text;
        throw std::runtime_error(last.empty() ? argv[1] + " failed (exit " + std::to_string(r.exit_code) + ")" : last);
    }
    progress = 1.0f;
}

// The clip of a request conditioned by its signal options (the command
// line's condition_clip): `frames` become every frame of the result and
// opt's list_in / list_out its in/out frames.
std::shared_ptr<const FrameStore> conditioned_clip(const AngleModel& model, const ExportRequest& q,
                                                   std::vector<int>& frames, SolveOptions& opt) {
    const bool clip = !q.clip_frames.empty();
    ConditionedClip c = condition_clip(model.store(), frames, clip ? q.options.list_in : 0,
                                       clip ? q.options.list_out : -1, q.signals, model.path());
    frames = all_source_frames(c.store->frames());
    opt.list_in = c.in;
    opt.list_out = c.out;
    return c.store;
}

// The AnyBody folder: the command line's own path (anybody/interpolation_files.hpp).
void export_anybody(const AngleModel& model, const ExportRequest& q, const std::atomic<bool>& cancel,
                    std::atomic<float>& progress) {
    // The command line's own path (anybody/interpolation_files.hpp): the
    // same solve, header, notes and files as `convert --to anybody` of
    // the edit, from the model's store and cache.
    InterpolationRequest iq;
    iq.in = model.path();
    iq.reference = q.options.reference;
    iq.hand = q.options.hand;
    iq.fps = q.options.fps;
    iq.store = model.store();
    iq.cache = model.cache();
    iq.source_frames = q.clip_frames.empty() ? q.source_frames : q.clip_frames;
    iq.list_in = q.options.list_in;
    iq.list_out = q.options.list_out;
    iq.arm = q.arm;
    if (q.signals) {
        SolveOptions opt = q.options;
        iq.store = conditioned_clip(model, q, iq.source_frames, opt);
        iq.cache = nullptr;
        iq.list_in = opt.list_in;
        iq.list_out = opt.list_out;
    }
    const InterpolationSet set = make_interpolation_files(iq);
    progress = 0.7f;
    if (cancel) return;
    std::filesystem::create_directories(q.out);
    write_files_together(q.out, set.files);
    progress = 1.0f;
}

// The glTF of a motion with its key times, named after the model's file,
// as `convert` writes it; a motion the writer refuses names the input.
void write_gltf_export(const AngleModel& model, const std::string& out, const Motion& motion,
                       std::vector<double> times_s, std::vector<std::string> notes, bool carpals_estimated) {
    GltfOptions g;
    g.frame = leap_gltf_frame();
    g.times_s = std::move(times_s);
    g.notes = std::move(notes);
    if (carpals_estimated) g.notes.push_back(kCarpalsEstimatedNote);
    g.animation_name = stem_of(model.path());
    try {
        write_gltf(out, motion, g);
    } catch (const std::invalid_argument& e) {
        throw InputError(model.path(), e.what());
    }
}

// BVH, CSV or glTF of both hands: convert --hand both's solve and writers
// (formats/both_hands.hpp). Returns the status notes.
std::string export_both_hands(const AngleModel& model, const ExportRequest& q, const TrackCache& cache,
                              const std::vector<int>& frames, const SolveOptions& opt, const std::atomic<bool>& cancel,
                              std::atomic<float>& progress) {
    const BothHands both = solve_both_hands(cache, frames, opt, model.path());
    progress = 0.5f;
    if (cancel) return {};
    std::string notes = "both hands, " + both.accepted + " frames";
    if (q.format == ExportFormat::Csv) {
        write_angles_csv(q.out, both_hands_angles(both, q.arm));
    } else {
        BothHandsMotion m = both_hands_motion(both, q.channels);
        for (const std::string& n : m.notes) notes += "; " + n;
        if (q.format == ExportFormat::Bvh)
            write_bvh(q.out, m.motion);
        else
            write_gltf_export(model, q.out, m.motion, std::move(m.times_s), m.notes,
                              both.sides.front().track.carpals_estimated);
    }
    progress = 1.0f;
    return notes;
}

}  // namespace

std::optional<SignalOptions> SignalForm::options() const {
    if (!on) return std::nullopt;
    if (resample_hz < 0 || !std::isfinite(resample_hz))
        throw std::invalid_argument("resample rate must be 0 (off) or a positive number of Hz");
    if (max_gap_ms < 0 || !std::isfinite(max_gap_ms))
        throw std::invalid_argument("max gap must be 0 (no filling) or a positive number of ms");
    SignalOptions o;  // as signal_options of the command line (app/cli/signal_args.cpp)
    o.resample_hz = resample_hz;
    o.max_gap_ms = max_gap_ms;
    o.fill_gaps = max_gap_ms > 0;
    if (filter != 0) {
        char words[96];
        if (filter == 2)
            std::snprintf(words, sizeof words, "butterworth:auto:%d", order);
        else
            std::snprintf(words, sizeof words, "butterworth:%.17g:%d", cutoff_hz, order);
        o.filter = parse_filter_spec(words);
    }
    return o;
}

bool holds_both_hands(ExportFormat f) {
    return f == ExportFormat::Bvh || f == ExportFormat::Csv || f == ExportFormat::Gltf;
}

std::string run_export(const AngleModel& model, const ExportRequest& q, const std::atomic<bool>& cancel,
                       std::atomic<float>& progress) {
    if (q.out.empty()) throw std::runtime_error("no output path given");
    if (q.format == ExportFormat::Png) {
        if (q.image.width <= 0) throw std::runtime_error("no picture to write to " + q.out);
        progress = 0.3f;
        const std::string png = render::encode_png(q.image);
        if (cancel) return {};
        write_file_atomic(q.out, png);
        progress = 1.0f;
        return {};
    }
    if (!model.available()) throw InputError(model.path(), "export needs a Leap recording or take");
    progress = 0.05f;
    if (q.format == ExportFormat::Take) {
        if (q.source_frames.empty()) throw std::runtime_error("no frames to write to " + q.out);
        write_take_range(model, q, cancel, progress);
        progress = 1.0f;
        return {};
    }
    if (q.format == ExportFormat::Report || q.format == ExportFormat::Compare) {
        run_tool_export(model, q, cancel, progress);
        return {};
    }
    if (q.format == ExportFormat::AnyBody) {
        export_anybody(model, q, cancel, progress);
        return {};
    }
    // The same solve as `rosemotion convert` (cmd_convert.cpp).
    std::shared_ptr<const TrackCache> cache = model.cache();
    std::vector<int> frames = q.clip_frames.empty() ? q.source_frames : q.clip_frames;
    SolveOptions opt = q.options;
    std::shared_ptr<const FrameStore> conditioned;
    if (q.signals) {
        conditioned = conditioned_clip(model, q, frames, opt);
        cache = TrackCache::build(conditioned);
        progress = 0.3f;
        if (cancel) return {};
    }
    if (q.both_hands && holds_both_hands(q.format))
        return export_both_hands(model, q, *cache, frames, opt, cancel, progress);
    SolveResult r = solve(*cache, frames, opt);
    progress = 0.5f;
    if (cancel) return {};
    switch (q.format) {
        case ExportFormat::Bvh:
            write_bvh(q.out, to_motion(r, q.channels));
            break;
        case ExportFormat::Csv: {
            JointAngles angles = angles_of(r, q.arm);
            if (conditioned)  // the `filled` column, as convert writes it for a conditioned take
                for (int sf : r.track.source_frames) {
                    const int h = conditioned->find_hand(sf, opt.hand);
                    angles.filled.push_back(h >= 0 && conditioned->hand_filled(sf, h) ? 1 : 0);
                }
            write_angles_csv(q.out, angles);
            break;
        }
        case ExportFormat::Gltf:
            write_gltf_export(model, q.out, to_motion(r, q.channels), r.times_s, {}, r.track.carpals_estimated);
            break;
        case ExportFormat::AnyBody:
            break;  // handled above
        case ExportFormat::Png:
        case ExportFormat::Take:
        case ExportFormat::Series:
        case ExportFormat::Sheet:
        case ExportFormat::Report:
        case ExportFormat::Compare:
            break;  // handled above or in start()
    }
    progress = 1.0f;
    return {};
}

ExportPanel::~ExportPanel() {
    cancel_ = true;
    if (series_) finish_series(true, {});
    if (worker_.joinable()) worker_.join();
}

void ExportPanel::wait() {
    while (series_) step(1e9);  // a series is drawn here (the caller's thread holds the GL context)
    if (worker_.joinable()) worker_.join();
}

void ExportPanel::join_if_done() {
    if (!running_ && worker_.joinable()) worker_.join();
}

std::string ExportPanel::status() const {
    std::lock_guard<std::mutex> l(mutex_);
    return status_;
}

std::string ExportPanel::error() const {
    std::lock_guard<std::mutex> l(mutex_);
    return error_;
}

bool ExportPanel::start(const std::shared_ptr<const AngleModel>& model, ExportRequest request,
                        const SnapshotFn& snapshot, const PictureFns& pictures) {
    join_if_done();
    if (running_ || !model) return false;
    const int w = std::clamp(request.png_width, 16, 8192), h = std::clamp(request.png_height, 16, 8192);
    if (request.format == ExportFormat::Png && snapshot) request.image = snapshot(w, h);
    if (request.format == ExportFormat::Series) return start_series(request, pictures, w, h);
    if (request.format == ExportFormat::Sheet) {
        const int cells = std::clamp(request.sheet_columns, 1, 20) * std::clamp(request.sheet_rows, 1, 20);
        const std::vector<int>& p = request.positions;
        std::vector<int> chosen;
        if (!p.empty())
            for (int i : render::evenly_spaced_frames(0, static_cast<int>(p.size()) - 1, cells))
                chosen.push_back(p[static_cast<std::size_t>(i)]);
        if (chosen.empty() || !pictures.sheet) {
            std::lock_guard<std::mutex> l(mutex_);
            error_ = "no frames for a contact sheet of " + request.out;
            return false;
        }
        try {
            request.image = pictures.sheet(chosen, std::clamp(request.sheet_columns, 1, 20), w, h);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> l(mutex_);
            error_ = request.out + ": " + e.what();
            return false;
        }
        request.format = ExportFormat::Png;  // the worker writes the picture
    }
    running_ = true;
    cancel_ = false;
    progress_ = 0;
    {
        std::lock_guard<std::mutex> l(mutex_);
        status_.clear();
        error_.clear();
    }
    worker_ = std::thread([this, model, q = std::move(request)] {
        std::string status, error;
        try {
            const std::string notes = run_export(*model, q, cancel_, progress_);
            status = cancel_ ? "Export cancelled: nothing written"
                             : "Wrote " + q.out + (notes.empty() ? "" : " (" + notes + ")");
        } catch (const std::exception& e) {
            error = e.what();
        }
        {
            std::lock_guard<std::mutex> l(mutex_);
            status_ = status;
            error_ = error;
        }
        running_ = false;
    });
    return true;
}

// The series: a temporary folder beside `out`, filled by step().
bool ExportPanel::start_series(const ExportRequest& q, const PictureFns& pictures, int w, int h) {
    namespace fs = std::filesystem;
    auto fail = [&](const std::string& e) {
        std::lock_guard<std::mutex> l(mutex_);
        status_.clear();
        error_ = e;
        return false;
    };
    if (q.out.empty()) return fail("no output folder given");
    if (!pictures.frame || q.positions.empty()) return fail("no frames for a series in " + q.out);
    std::error_code ec;
    const fs::path out = fs::absolute(q.out);
    if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
        return fail(q.out + ": exists and is not an empty folder (the series would mix with it)");
    if (!fs::is_directory(out.parent_path(), ec))
        return fail(q.out + ": the folder " + out.parent_path().string() + " does not exist");
    auto s = std::make_unique<Series>();
    for (std::size_t i = 0; i < q.positions.size(); i += static_cast<std::size_t>(std::max(1, q.series_step)))
        s->positions.push_back(q.positions[i]);
    s->width = w;
    s->height = h;
    s->out = out.string();
    s->tmp = (out.parent_path() / ("." + out.filename().string() + ".partial-" + std::to_string(::getpid()))).string();
    fs::remove_all(s->tmp, ec);
    fs::create_directory(s->tmp, ec);
    if (ec) return fail(q.out + ": cannot create " + s->tmp + ": " + ec.message());
    try {
        if (pictures.series) {
            s->draw = pictures.series(s->positions, w, h);
        } else {
            s->draw = [frame = pictures.frame, w, h](int p) { return frame(p, w, h); };
        }
    } catch (const std::exception& e) {
        fs::remove_all(s->tmp, ec);
        return fail(q.out + ": " + e.what());
    }
    s->writer = std::make_unique<render::PngWriterThread>(2);
    series_ = std::move(s);
    running_ = true;
    cancel_ = false;
    progress_ = 0;
    std::lock_guard<std::mutex> l(mutex_);
    status_.clear();
    error_.clear();
    return true;
}

void ExportPanel::step(double budget_ms) {
    if (!series_) return;
    Series& s = *series_;
    const auto t0 = std::chrono::steady_clock::now();
    try {
        while (!cancel_ && s.next < s.positions.size()) {
            const int p = s.positions[s.next++];
            char name[32];
            std::snprintf(name, sizeof name, "frame_%06d.png", p + 1);
            s.writer->push(s.tmp + "/" + name, s.draw(p));
            progress_ = static_cast<float>(s.next) / static_cast<float>(s.positions.size());
            if (std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() >= budget_ms)
                break;
        }
        if (cancel_)
            finish_series(true, {});
        else if (s.next >= s.positions.size())
            finish_series(false, {});
    } catch (const std::exception& e) {
        finish_series(true, s.out + ": " + e.what());
    }
}

void ExportPanel::finish_series(bool cancelled, const std::string& error) {
    namespace fs = std::filesystem;
    Series& s = *series_;
    std::string err = error, status;
    try {
        s.writer->finish();
    } catch (const std::exception& e) {
        if (err.empty()) err = s.out + ": " + e.what();
    }
    s.writer.reset();
    std::error_code ec;
    if (!cancelled && err.empty()) {
        fs::remove(s.out, ec);  // an empty folder (checked at the start)
        fs::rename(s.tmp, s.out, ec);
        if (ec)
            err = s.out + ": " + ec.message();
        else
            status = "Wrote " + std::to_string(s.positions.size()) + " frames to " + s.out;
    }
    if (cancelled || !err.empty()) {
        fs::remove_all(s.tmp, ec);
        if (err.empty()) status = "Export cancelled: nothing written";
    }
    {
        std::lock_guard<std::mutex> l(mutex_);
        status_ = status;
        error_ = err;
    }
    series_.reset();
    running_ = false;
}

void ExportPanel::set_path(const std::string& path) {
    std::snprintf(path_buf_, sizeof path_buf_, "%s", path.c_str());
    path_auto_ = false;
}

void ExportPanel::set_default_base(const std::string& base) {
    if (base == base_) return;
    base_ = base;
    path_auto_ = true;
    auto_path();
}

void ExportPanel::auto_path() {
    if (!path_auto_ || base_.empty()) return;
    static const char* suffix[] = {".bvh",       ".csv",    ".glb",       "-anybody",     ".png",
                                   "-clip.take", "-frames", "-sheet.png", "-report.html", "-compare"};
    std::snprintf(path_buf_, sizeof path_buf_, "%s%s", base_.c_str(), suffix[static_cast<int>(form.format)]);
}

// The signal options of the angle exports (docs/signals.md 5: the command
// line's --resample, --filter, --max-gap).
namespace {
// True when the form's height changed (the window is fitted again).
bool draw_signal_form(SignalForm& f) {
    bool changed = ImGui::Checkbox("Resample / filter / fill gaps", &f.on);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Condition the clip before the solve, as rosemotion convert --resample --filter --max-gap");
    if (!f.on) return changed;
    ImGui::Indent();
    changed = signal_fields(f) || changed;
    ImGui::Unindent();
    return changed;
}
}  // namespace

bool signal_fields(SignalForm& f) {
    ImGui::InputDouble("Resample Hz", &f.resample_hz, 10, 50, "%.3f");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(
            "0: the recording's times (a filter resamples at the median rate); positions cubic, "
            "bases SLERP");
    const char* filters[] = {"No filter", "Butterworth, cutoff", "Butterworth, cutoff from the data (Winter)"};
    bool changed = ImGui::Combo("Filter", &f.filter, filters, 3);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Zero-lag low-pass (forward and backward), docs/signals.md 3");
    if (f.filter == 1) ImGui::InputDouble("Cutoff Hz", &f.cutoff_hz, 0.5, 1, "%.2f");
    if (f.filter != 0) {
        ImGui::InputInt("Order", &f.order, 2, 2);
        f.order = std::clamp(f.order, 2, 16);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Zero-lag order, even: two passes of half the order");
    }
    ImGui::InputDouble("Max gap ms", &f.max_gap_ms, 10, 50, "%.0f");
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Fill holes of at most this length (cubic, SLERP; marked filled); 0: no filling");
    return changed;
}

// The window: format, its options, the path, the range, Export / progress and Cancel.
// Over 100 lines: one form whose parts depend on the format.
void ExportPanel::draw(const std::shared_ptr<const AngleModel>& model, const std::vector<int>& frames,
                       const std::vector<int>& positions, const SnapshotFn& snapshot, const PictureFns& pictures) {
    step();
    join_if_done();
    if (!open) return;
    ImGui::SetNextWindowSize(ImVec2(ImGui::GetFontSize() * 32, 0), ImGuiCond_Appearing);
    if (refit_width_ > 0) {  // the signal options opened or closed: fit the height again
        ImGui::SetNextWindowSize(ImVec2(refit_width_, 0), ImGuiCond_Always);
        refit_width_ = 0;
    }
    const ImVec2 ds = ImGui::GetIO().DisplaySize;
    ImGui::SetNextWindowPos(ImVec2(ds.x * 0.5f, ds.y * 0.4f), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
    if (!ImGui::Begin("Export", &open, ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
        ImGui::End();
        return;
    }
    const char* formats[] = {"BVH",
                             "CSV angle table",
                             "glTF (.glb)",
                             "AnyBody folder",
                             "PNG snapshot of the viewport",
                             "New take (.take, the raw frames)",
                             "Frame series (PNG per frame)",
                             "Contact sheet (one PNG)",
                             "Report (one HTML page)",
                             "Comparison with a reference"};
    int fmt = static_cast<int>(form.format);
    ImGui::PushItemWidth(-ImGui::GetFontSize() * 7);
    if (ImGui::Combo("Format", &fmt, formats, IM_ARRAYSIZE(formats))) {
        form.format = static_cast<ExportFormat>(fmt);
        auto_path();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("What to write: angles as rosemotion convert, pictures as rosemotion render");
    const bool picture =
        form.format == ExportFormat::Png || form.format == ExportFormat::Series || form.format == ExportFormat::Sheet;
    if (!picture && (!model || !model->available())) {
        ImGui::TextWrapped("Export of angles needs a Leap recording or take.");
        ImGui::PopItemWidth();
        ImGui::End();
        return;
    }
    if (picture) {
        ImGui::InputInt(form.format == ExportFormat::Sheet ? "Cell width" : "Width", &form.png_width, 16, 160);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Pixels (16 .. 8192)");
        ImGui::InputInt(form.format == ExportFormat::Sheet ? "Cell height" : "Height", &form.png_height, 16, 160);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Pixels (16 .. 8192)");
    }
    if (form.format == ExportFormat::Series) {
        ImGui::InputInt("Every Nth", &form.series_step);
        form.series_step = std::clamp(form.series_step, 1, 100000);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Write every Nth frame of the in/out range");
    }
    if (form.format == ExportFormat::Sheet) {
        ImGui::InputInt("Columns", &form.sheet_columns);
        ImGui::InputInt("Rows", &form.sheet_rows);
        form.sheet_columns = std::clamp(form.sheet_columns, 1, 20);
        form.sheet_rows = std::clamp(form.sheet_rows, 1, 20);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Cells spread evenly over the in/out range");
    }
    const bool tool = form.format == ExportFormat::Report || form.format == ExportFormat::Compare;
    if (tool) {
        if (ImGui::InputText(form.format == ExportFormat::Compare ? "Reference" : "Compare with", ref_buf_,
                             sizeof ref_buf_))
            form.compare_ref = ref_buf_;
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Tracker table, time,angle CSV, take, recording or BVH of the same movement%s",
                              form.format == ExportFormat::Report ? " (optional)" : "");
        ImGui::TextDisabled("Runs rosemotion %s in the background",
                            form.format == ExportFormat::Report ? "report" : "compare");
    }
    if (!picture && form.format != ExportFormat::Take) {
        const char* refs[] = {"First frame", "AnyBody horizontal", "AnyBody vertical"};
        int ref = static_cast<int>(form.options.reference);
        if (ImGui::Combo("Reference", &ref, refs, 3)) form.options.reference = static_cast<ReferenceMode>(ref);
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The pose the angles are measured from");
        // Both: BVH, CSV and glTF hold two hands (as convert --hand both).
        const bool two = holds_both_hands(form.format);
        int hand = two && form.both_hands ? 2 : form.options.hand == HandType::Left ? 0 : 1;
        const char* hands[] = {"Left", "Right", "Both"};
        if (ImGui::Combo("Hand", &hand, hands, two ? 3 : 2)) {
            form.both_hands = hand == 2;
            if (hand < 2) form.options.hand = hand == 0 ? HandType::Left : HandType::Right;
        }
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip(two ? "Which hand is solved and written; Both: each hand solved on its own, one file"
                                  : "Which hand is solved and written (this format holds one)");
        if (form.format == ExportFormat::Bvh || form.format == ExportFormat::Gltf) {
            int ch = form.channels == BvhChannels::Position ? 1 : 0;
            const char* chans[] = {"Rotation (root 6, others 3)", "Position (6 everywhere)"};
            if (ImGui::Combo("Channels", &ch, chans, 2))
                form.channels = ch ? BvhChannels::Position : BvhChannels::Rotation;
            if (ImGui::IsItemHovered()) ImGui::SetTooltip("BVH channel layout (docs/bvh.md)");
        }
    }
    const bool angles = form.format == ExportFormat::Bvh || form.format == ExportFormat::Csv ||
                        form.format == ExportFormat::Gltf || form.format == ExportFormat::AnyBody;
    if (angles && draw_signal_form(signal_form)) refit_width_ = ImGui::GetWindowWidth();
    const bool folder = form.format == ExportFormat::AnyBody || form.format == ExportFormat::Series ||
                        form.format == ExportFormat::Compare;
    if (ImGui::InputText(folder ? "Folder" : "File", path_buf_, sizeof path_buf_)) path_auto_ = false;
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip(folder ? "Written as a whole when complete"
                                 : "Written to a temporary file, then renamed into place");
    ImGui::PopItemWidth();
    if (form.format == ExportFormat::Png)
        ImGui::TextDisabled("The frame at the playhead, as the viewport shows it");
    else if (picture)
        ImGui::TextDisabled("%zu frames of the in/out range, as the viewport shows them", positions.size());
    else
        ImGui::TextDisabled("%zu source frames (the in/out range)", frames.size());
    ImGui::Separator();
    if (running_) {
        ImGui::ProgressBar(progress_, ImVec2(-ImGui::GetFontSize() * 6, 0));
        ImGui::SameLine();
        if (ImGui::Button("Cancel", ImVec2(-1, 0))) cancel();
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("Stop; nothing is left behind");
    } else {
        if (ImGui::Button("Export", ImVec2(ImGui::GetFontSize() * 8, 0))) {
            ExportRequest q = form;
            q.out = path_buf_;
            q.source_frames = frames;
            q.positions = positions;
            if (fill_clip) fill_clip(q);
            try {
                if (angles) q.signals = signal_form.options();
                start(model, std::move(q), snapshot, pictures);
            } catch (const std::invalid_argument& e) {
                std::lock_guard<std::mutex> l(mutex_);
                status_.clear();
                error_ = std::string("signal options: ") + e.what();
            }
        }
        const std::string e = error(), s = status();
        if (e + s != shown_message_) {  // a message came or went: fit the height again
            shown_message_ = e + s;
            refit_width_ = ImGui::GetWindowWidth();
        }
        if (!e.empty()) {
            ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1));
            ImGui::TextWrapped("%s", e.c_str());
            ImGui::PopStyleColor();
        } else if (!s.empty()) {
            ImGui::TextWrapped("%s", s.c_str());
        }
    }
    ImGui::End();
}

}  // namespace rosemotion::editor
