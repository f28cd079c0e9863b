// `rosemotion render`: the command-line face of render_job.cpp.
#include "commands.hpp"
#include "render_job.hpp"
#include "signal_args.hpp"

#include <memory>

namespace rosemotion::app {

void add_render_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand(
        "render",
        "Draw frames of a recording, take or BVH to PNG, headless (OSMesa): one frame, a numbered series "
        "or a contact sheet");
    auto a = std::make_shared<RenderArgs>();
    auto frame = std::make_shared<int>(0);
    auto signals = std::make_shared<SignalArgs>();
    auto time = std::make_shared<double>(0);
    cmd->add_option("IN", a->input, "Leap recording (.json, .json.lz, JSON lines), take or BVH file")->required();
    auto* o_frame = cmd->add_option("--frame", *frame, "draw frame N (1-based)");
    auto* o_time = cmd->add_option("--time", *time, "draw the frame nearest to T seconds from the first frame");
    cmd->add_option(
        "--frames", a->frames,
        "A:B[:STEP]: draw frames A..B (1-based, inclusive) as DIR/frame_NNNNNN.png; with --sheet, the range "
        "the cells are spread over");
    cmd->add_option("--sheet", a->sheet,
                    "CxR: a contact sheet of C columns and R rows of evenly spaced frames, with "
                    "frame numbers and times under each cell");
    cmd->add_option("--out", a->out, "output PNG (a folder for --frames)")->required();
    cmd->add_option("--size", a->size,
                    "WxH pixels of the picture (of one cell for --sheet); default 1280x720, "
                    "320x240 per sheet cell");
    cmd->add_option("--view", a->view,
                    "camera preset: front, side, top or sensor (from below, as the Leap sees the hand)")
        ->capture_default_str();
    cmd->add_option("--camera", a->camera,
                    "AZ,EL[,DIST]: orbit camera angles in degrees (azimuth about +y from +z, "
                    "elevation) and distance in scene units; overrides --view");
    cmd->add_flag("--ortho", a->ortho, "orthographic projection");
    cmd->add_option("--reference", a->reference,
                    "pose --ghost reference draws: first-frame (default), anybody-horizontal or anybody-vertical");
    cmd->add_option("--ghost", a->ghost,
                    "second pose in ghost style: 'reference' (the pose angles are measured from) "
                    "or another recording/BVH file, at the same time");
    cmd->add_option("--trail", a->trail, "draw the path of this joint (e.g. RightHandIndex4_Nub) over --trail-window");
    cmd->add_option("--trail-window", a->trail_window_s, "seconds of trail before the frame")->capture_default_str();
    cmd->add_flag("--labels", a->labels, "label the joints");
    cmd->add_flag("--caption", a->caption, "write the frame number and time in the corner");
    cmd->add_flag("--no-grid", a->no_grid, "no floor grid");
    cmd->add_flag("--no-axes", a->no_axes, "no orientation gizmo");
    cmd->add_flag("--no-antialias", a->no_antialias, "hard edges (a little faster)");
    cmd->add_flag("--quiet", a->quiet, "print nothing on success");
    add_signal_options(cmd, *signals);
    cmd->callback([&run, a, frame, time, o_frame, o_time, signals] {
        if (o_frame->count()) a->frame = *frame;
        if (o_time->count()) a->time_s = *time;
        run = [a, signals] {
            if (!signal_options(*signals, false, a->signals)) return 2;
            return run_render(*a);
        };
    });
}

}  // namespace rosemotion::app
