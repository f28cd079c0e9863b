// AnyBody interpolation files from any input (a Leap recording, a take, a
// BVH with the 27-node hand, or an edit's clip of a store): the one path
// `convert --to anybody`, `anybody run --from` and the editor's export use
// (docs/anyscript.md).
#pragma once

#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"
#include "solve/track_cache.hpp"

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rosemotion {

struct InterpolationRequest {
    std::string in;
    ReferenceMode reference = ReferenceMode::AnyBodyHorizontal;
    bool reference_given = false;  ///< on the command line (a BVH keeps its stored angles; we say so)
    HandType hand = HandType::Right;
    double fps = 0;           ///< frame-rate limit, 0 = none
    int first = 0, last = 0;  ///< 1-based inclusive range, 0 = open
    std::string range_text;   ///< as typed, for the header notes
    /// An edit's source and clip frames (convert of an .rmedit): when `store`
    /// is set, `in` is not read; the solve runs over `source_frames`.
    std::shared_ptr<const FrameStore> store;
    std::vector<int> source_frames;
    /// The store's track cache when the caller has one (the editor): reused,
    /// not rebuilt. Optional.
    std::shared_ptr<const TrackCache> cache;
    int list_in = 0, list_out = -1;  ///< the in/out positions in source_frames (SolveOptions)
    /// Without arm data: wrist/elbow not measured (neutral posture) or the identity-arm estimate.
    ArmEstimate arm = ArmEstimate::NotMeasured;
    /// Called with each note for the user, in order, as it arises ("warning:
    /// ..." from a BVH reader, "note: ..." from a recording's reader or the
    /// solve), before any error is thrown. Optional.
    std::function<void(const std::string&)> on_note;
};

/// The request from the command-line words both commands share.
InterpolationRequest interpolation_request(const std::string& in, ReferenceMode reference, bool reference_given,
                                           const std::string& hand, double fps, int first, int last,
                                           const std::string& range_text);

struct InterpolationSet {
    std::vector<NamedText> files;
    int frames = 0;
    std::string reference;  ///< what the angles are relative to, for messages
    std::string summary;    ///< e.g. "412 of 431 frames accepted (right hand, ...)"
};

/// Loads the input (a take straight into a float store, never decoded into
/// frames), solves it (or takes a BVH's stored angles) and formats the nine
/// files. Throws InputError for bad input. Notes go to request.on_note.
InterpolationSet make_interpolation_files(const InterpolationRequest& request);

}  // namespace rosemotion
