// The export panel (File > Export): BVH (channel mode, reference, hand),
// CSV angle table, glTF, the AnyBody folder (each with the signal options:
// resample, filter, gap filling, as convert --resample / --filter /
// --max-gap) and a new take (.take, the raw
// frames) of the opened file over a list of source frames (the in/out range
// of the current clip, EditorApp::range_frames), run on a worker thread with a progress bar and
// cancel while the UI keeps drawing. The files are those of `rosemotion
// convert` for the same frames and options (the same solve and writers,
// which write atomically: temp file + rename, so a failed or cancelled
// export leaves no half-written file). Errors show in the window.
#pragma once

#include "editor/angle_model.hpp"

#include "render/headless.hpp"
#include "render/image.hpp"
#include "signal/conditioning.hpp"
#include "solve/angles.hpp"

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::editor {

/// Report and Compare run `rosemotion report` / `rosemotion compare` as a
/// child process (their own headless GL context, cancel by signal).
enum class ExportFormat { Bvh, Csv, Gltf, AnyBody, Png, Take, Series, Sheet, Report, Compare };

/// Draws the viewport's current frame at width x height (main thread, GL).
using SnapshotFn = std::function<render::Image(int width, int height)>;

/// Pictures of clip positions drawn on the main thread (GL) for the frame
/// series and the contact sheet, with the viewport's scene and camera
/// (render/scene_builder.hpp, the code `rosemotion render` uses).
struct PictureFns {
    /// One clip position at width x height pixels.
    std::function<render::Image(int position, int width, int height)> frame;
    /// A frame series of these positions at width x height pixels: returns
    /// what draws each of them, as `rosemotion render --frames` draws the
    /// same frames (its style, the viewport's camera angles, framed once
    /// over all of them). Empty: the series uses `frame`.
    std::function<std::function<render::Image(int position)>(const std::vector<int>& positions, int width, int height)>
        series;
    /// A contact sheet of these positions in `columns` columns of cells of
    /// cell_width x cell_height (render::draw_contact_sheet).
    std::function<render::Image(const std::vector<int>& positions, int columns, int cell_width, int cell_height)> sheet;
};

struct ExportRequest {
    ExportFormat format = ExportFormat::Bvh;
    std::string out;       ///< file (folder for AnyBody)
    SolveOptions options;  ///< reference and hand
    /// BVH, CSV, glTF: both hands in one file, each solved on its own
    /// (formats/both_hands.hpp, as `convert --hand both`); options.hand is
    /// then unused. The other formats hold one hand.
    bool both_hands = false;
    BvhChannels channels = BvhChannels::Rotation;
    std::vector<int> source_frames;  ///< 0-based, in order
    /// The whole clip (clip order) the in/out range lies in, and the range's
    /// positions in it (options.list_in / list_out): the angle exports solve
    /// over it as `rosemotion convert` of the edit does, so the first
    /// accepted frame is the clip's (docs/angles.md 5.3). Empty: solve
    /// source_frames alone.
    std::vector<int> clip_frames;
    ArmEstimate arm = ArmEstimate::NotMeasured;  ///< as the CLI's --arm-estimate (default: not measured)
    int png_width = 1920, png_height = 1080;     ///< PNG snapshot, series frame or sheet cell size, pixels
    render::Image image;                         ///< PNG, Sheet: the picture (taken on the main thread by start)
    std::vector<int> positions;                  ///< Series, Sheet: the clip positions of the in/out range
    int series_step = 1;                         ///< Series: every Nth frame
    int sheet_columns = 4, sheet_rows = 3;       ///< Sheet: cells (spread evenly over the range)
    std::string compare_ref;  ///< Compare (and optionally Report): the reference measurement (docs/report.md)
    std::string compare_joint = "RightHandIndex3";
    /// Report, Compare: the `rosemotion` executable to run; empty: this
    /// program when it is rosemotion, else `rosemotion` beside it or in PATH.
    std::string cli;
    /// BVH, CSV, glTF, AnyBody: resampling, filter and gap filling of the
    /// clip before the solve, as `rosemotion convert` of the edit with
    /// --resample / --filter / --max-gap (signal/conditioning.hpp:
    /// condition_clip). Empty: the frames as read.
    std::optional<SignalOptions> signals;
};

/// The signal part of the export window, as the command line's options.
struct SignalForm {
    bool on = false;
    double resample_hz = 0;  ///< 0: the source's times (a filter resamples at the median rate)
    int filter = 0;          ///< 0 none, 1 Butterworth at cutoff_hz, 2 Butterworth auto (Winter)
    double cutoff_hz = 6;
    int order = 4;  ///< zero-lag order, even 2..16
    double max_gap_ms = 200;
    /// The SignalOptions `convert --resample R --filter butterworth:C:O
    /// --max-gap G` makes (the filter words parsed by parse_filter_spec).
    /// Throws std::invalid_argument with the command line's message.
    std::optional<SignalOptions> options() const;
};

/// The fields of a SignalForm but its `on` switch (resample rate, filter,
/// cutoff, order, max gap), as ImGui widgets; true when the filter kind
/// changed (and with it the fields shown). The
/// export window and the curves panel's filter popup.
bool signal_fields(SignalForm& f);

/// Whether a request of this format can hold both hands.
bool holds_both_hands(ExportFormat f);

/// Runs one request synchronously (the worker calls it). `cancel` is looked
/// at between the solve and the write; `progress` goes 0..1. Returns notes
/// for the status line (both hands: the frames accepted per side, where a
/// side holds its last pose), "" for none. Throws InputError /
/// std::runtime_error naming the file.
std::string run_export(const AngleModel& model, const ExportRequest& request, const std::atomic<bool>& cancel,
                       std::atomic<float>& progress);

class ExportPanel {
public:
    ~ExportPanel();
    bool open = false;
    /// Fills a request's clip_frames and options.list_in / list_out from the
    /// current clip (set by the editor; called when Export is pressed).
    std::function<void(ExportRequest&)> fill_clip;
    /// Draws the window when open (an ImGui frame must be active).
    /// `frames` is the list to export (export_frames of the editor).
    void draw(const std::shared_ptr<const AngleModel>& model, const std::vector<int>& frames,
              const std::vector<int>& positions, const SnapshotFn& snapshot, const PictureFns& pictures);
    /// Starts an export on the worker thread (false while one runs). A PNG
    /// request's picture is taken first with `snapshot`, a sheet's with
    /// `pictures.sheet` (here, on the caller's thread). A series is drawn by
    /// step() on the caller's thread, a few frames per UI frame, into a
    /// temporary folder beside `out` (PNGs encoded and written by a
    /// render::PngWriterThread) renamed to `out` when complete; Cancel or a
    /// failure removes it. `out` must not exist or be an empty folder.
    bool start(const std::shared_ptr<const AngleModel>& model, ExportRequest request, const SnapshotFn& snapshot = {},
               const PictureFns& pictures = {});
    /// Draws the next frames of a running series (main thread, GL; about
    /// `budget_ms` of drawing, at least one frame). draw() calls it.
    void step(double budget_ms = 8);
    bool running() const { return running_; }
    /// Waits for the worker (tests).
    void wait();
    void cancel() { cancel_ = true; }
    float progress() const { return progress_; }
    /// The last finished export's message ("" while running) and error.
    std::string status() const;
    std::string error() const;

    ExportRequest form;  ///< what the window edits
    SignalForm signal_form;
    /// Sets the path field of the window (no longer chosen automatically).
    void set_path(const std::string& path);
    /// Where outputs go by default: `base` is the source's folder and stem
    /// ("/data/pinch"); the path field follows the format ("pinch.bvh",
    /// "pinch-anybody/", "pinch-frames/" ...) until the user types one.
    void set_default_base(const std::string& base);
    /// The path field follows the format again (when the user has not typed one).
    void auto_path();

private:
    void join_if_done();
    bool start_series(const ExportRequest& q, const PictureFns& pictures, int w, int h);
    void finish_series(bool cancelled, const std::string& error);
    struct Series {
        std::vector<int> positions;
        std::size_t next = 0;
        int width = 0, height = 0;
        std::string out, tmp;
        std::function<render::Image(int position)> draw;
        std::unique_ptr<render::PngWriterThread> writer;
    };
    std::unique_ptr<Series> series_;
    std::thread worker_;
    std::atomic<bool> running_{false}, cancel_{false};
    std::atomic<float> progress_{0};
    mutable std::mutex mutex_;
    std::string status_, error_;
    char path_buf_[1024] = "";
    char ref_buf_[1024] = "";
    std::string base_;
    bool path_auto_ = true;
    std::string shown_message_;  // the status or error the window showed last
    float refit_width_ = 0;      // > 0: fit the window's height in the next frame (at this width)
};

}  // namespace rosemotion::editor
