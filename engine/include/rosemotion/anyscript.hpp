// AnyBody interpolation files (AnyScript data files, docs/pipeline.md 5 and
// docs/formats.md 5.1): the writer, a reader that keeps every statement and
// comment, and the frame cut.
//
// Units: angles in degrees (as the BVH rotation channels, pipeline.md 3),
// lengths in metres in FingerLength.any (the skeleton's offsets are mm),
// TimeSerie normalised 0..1. Frames are 1-based wherever a range is given.
#pragma once

#include "rosemotion/angles.hpp"
#include "rosemotion/motion.hpp"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rosemotion {

// ---- writing -----------------------------------------------------------------

/// A file to write: a name inside the target folder and its whole content.
struct NamedText {
    std::string name;
    std::string text;
};

/// What the header comment of every written file says besides the tool.
struct InterpolationHeader {
    std::string source;                ///< input file (as the user named it)
    std::string reference;             ///< e.g. "anybody-horizontal", or "as stored in the BVH channels"
    std::vector<std::string> notes;    ///< one line each, e.g. "arm estimated: ..."
};

/// The nine files of pipeline.md 5, in this order: Finger1.any .. Finger5.any,
/// Wrist.any, Elbow.any, TimeSeries.any, FingerLength.any.
///
/// `angles` holds one row per frame; joints are looked up by name, so any
/// joint order (e.g. a BVH's) works. `skeleton` gives the rest offsets (mm) of
/// the 27 hand nodes; their names start with Right or Left (a left hand is
/// taken in the mirrored right-hand convention the solver uses; the AnyBody
/// variable names are the same). Rules:
/// - fingers and wrist: X = flexion, Y = abduction, Z = deviation, negated;
///   elbow: ElbowPronationVec = 95 + Z, ElbowFlexionPlotVec = X,
///   ElbowAbductionPlotVec = Y (not negated);
/// - angles with 2 decimals, classic locale, a value that rounds to zero is
///   written "0.00" (never "-0.00");
/// - TimeSerie: N values i/(N-1), 5 decimals, more only when 5 would print
///   two equal neighbours (over ~10^5 frames), so T stays strictly increasing;
/// - FingerLength: `Name = DesignVar(metres);`, shortest round-trip fixed
///   notation (no exponent), HandBreadth = HandLength * 0.098 / 0.2.
/// Vectors are wrapped 10 values per line. Throws std::invalid_argument for
/// fewer than 2 frames, a missing hand joint, or non-finite values.
std::vector<NamedText> format_interpolation_files(const JointAngles& angles, const Skeleton& skeleton,
                                                  const InterpolationHeader& header);

/// format_interpolation_files, then write_files_together into `dir` (which
/// must exist). Returns the paths written.
std::vector<std::string> write_interpolation_files(const std::string& dir, const JointAngles& angles,
                                                   const Skeleton& skeleton, const InterpolationHeader& header);

/// Writes several files so that they all appear whole or none changes:
/// every content goes to a temporary file beside its target first (flushed);
/// only then are they renamed into place. If a write fails, the temporaries
/// are removed and no target is touched; if a rename fails, the targets
/// already replaced are restored from hard-link backups (or removed when
/// they did not exist). Throws std::runtime_error naming the path.
void write_files_together(const std::string& dir, const std::vector<NamedText>& files);

/// Fixed 2-decimal angle text as written ("0.00" for a rounded zero).
std::string format_angle_2(double deg);
/// TimeSerie values for n >= 2 frames: i/(n-1) with `decimals_out` decimals
/// (5, or more when 5 would repeat a value).
std::vector<std::string> format_time_serie(int n, int* decimals_out = nullptr);

/// The rest skeleton of a BVH with the 27-node hand (Right... or Left...
/// names; other joints may be present and are dropped). Offsets are the
/// BVH OFFSETs; in a position-mode BVH (a non-root hand joint with position
/// channels, whose OFFSETs are 0) they are the bone vectors of frame
/// `frame` (0-based) by forward kinematics, whose lengths are the position
/// channel values. Throws InputError(file, ...) naming a missing joint.
Skeleton hand_rest_skeleton(const Motion& motion, const std::string& file, int frame = 0);

// ---- reading -----------------------------------------------------------------

/// The value of a statement, as far as the reader understands it.
struct AnyValue {
    enum class Kind {
        Number,      ///< `1.5` (numbers[0])
        Vector,      ///< `{1, -2.5, 3}`: numbers and their source spelling
        Rows,        ///< `{{1, 2}, {3, 4}}`: numeric rows of equal length
        References,  ///< `{A, B, C}`: names (AnyMatrix of vectors)
        DesignVar,   ///< `DesignVar(1.5)` (numbers[0])
        Raw,         ///< anything else, kept as text (expressions, folders)
    };
    Kind kind = Kind::Raw;
    std::vector<double> numbers;
    std::vector<std::string> spelling;          ///< Vector, Number, DesignVar: the source text of each number
    std::vector<std::vector<double>> rows;
    std::vector<std::string> refs;
    bool transposed = false;                    ///< a `'` after the braces
    std::string raw;                            ///< Raw: the value text between the operator and ';'
};

/// One item of a file, in file order.
struct AnyItem {
    enum class Kind {
        Comment,       ///< `// ...` (without the line end) or `/* ... */`
        Preprocessor,  ///< `#include ...` etc., to the end of the line
        Statement,     ///< `[Type] Name = value;` or any other `...;`
    };
    Kind kind = Kind::Statement;
    std::string leading;   ///< white space before the item, verbatim (the first item's also holds a UTF-8 BOM)
    std::string text;      ///< the item's source text, verbatim (a statement up to and with its ';')
    std::int64_t line = 0, column = 0;   ///< 1-based position of the item's first character
    // Statements of the form `[Type] Name op value;` (otherwise name is empty
    // and value is Raw with the whole statement):
    std::string type;      ///< "AnyVector", "AnyMatrix", "AnyVar", ... or "" for an assignment
    std::string name;      ///< possibly dotted, e.g. Main.Study.nStep
    std::string op;        ///< "=" or "??="
    AnyValue value;
    std::vector<std::string> inner_comments;   ///< comments inside the statement, verbatim
    bool modified = false;  ///< format_anyscript regenerates the statement instead of `text`

    bool is_vector() const { return kind == Kind::Statement && value.kind == AnyValue::Kind::Vector; }
    /// Replaces a vector's values by these spellings (each a number) and marks
    /// the statement modified.
    void set_vector(std::vector<std::string> spellings);
};

struct AnyScriptModel {
    std::string file;
    std::vector<AnyItem> items;
    std::string trailing;   ///< white space after the last item

    /// The statement named `name`, or nullptr.
    const AnyItem* find(const std::string& name) const;
    AnyItem* find(const std::string& name);
    /// Every Vector statement, in file order.
    std::vector<const AnyItem*> vectors() const;
};

/// Parses an AnyScript data file: declarations `AnyVector V = {...};`,
/// `AnyMatrix M = {A, B, C}';` or `{{...}, {...}}`, `AnyVar x = 1.5;`,
/// assignments `Name = DesignVar(value);` / `Name = value;`, `??=`, `//` and
/// `/* */` comments, preprocessor lines, line breaks anywhere. Statements it
/// does not model (expressions, folders, references) are kept verbatim as Raw.
/// A UTF-8 BOM is accepted. Throws InputError "file:line:column: expected
/// ..." for an unterminated comment or string, unbalanced brackets, a
/// missing ';' or '=', rows of different lengths, a bad number, a stray
/// character.
AnyScriptModel parse_anyscript(std::string_view text, const std::string& file);
/// read_file + parse_anyscript.
AnyScriptModel read_anyscript(const std::string& path);

/// The file text of a model: every item as it was read (leading white space
/// and text), except modified statements, which are regenerated as
/// `Type Name op {` + values 10 per line + `};` (their inner comments go on
/// lines before them; CRLF when the file uses CRLF). An unmodified model
/// gives back the exact input bytes.
std::string format_anyscript(const AnyScriptModel& model);

/// `Type Name op {values};` wrapped 10 values per line (shared by the
/// writer and the cut).
std::string format_vector_statement(const std::string& type, const std::string& name, const std::string& op,
                                    const std::vector<std::string>& spellings);

// ---- cutting -----------------------------------------------------------------

struct CutResult {
    int frames_before = 0;   ///< length of every vector before the cut
    int frames_after = 0;
    std::vector<std::string> files;   ///< the files rewritten
    int time_decimals = 5;
};

/// Keeps frames first..last (1-based, inclusive; 0 = open end) in every
/// vector of every interpolation file (*.any, not hidden) in `dir`, and
/// re-spaces TimeSerie from 0 to 1 over the kept frames (format_time_serie).
/// Kept values keep their exact spelling; every other item is unchanged.
/// Files without vectors (FingerLength.any) are left alone. All rewritten
/// files are replaced together or none (write_files_together).
/// Throws InputError for: no interpolation file in dir, no TimeSerie vector,
/// vectors of different lengths (names both, with locations), an AnyVector
/// whose value is not a list of numbers, a range outside 1..N or keeping
/// fewer than 2 frames, and any parse error.
CutResult cut_interpolation_dir(const std::string& dir, int first, int last);

}  // namespace rosemotion
