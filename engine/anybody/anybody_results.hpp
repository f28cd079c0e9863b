// Reading what AnyBody gives back (docs/anyscript.md 10): the console log of
// AnyBodyCon with its dumped values, an AnyBody output file (AnyOutputFile,
// a text table), and a saved study output (.anydata.h5, HDF5).
//
// All three come down to named numeric series: a model path such as
// Main.MyStudy.Output.Model.Femur.r and an array with a shape (first
// dimension = time steps for study outputs).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rosemotion {

/// A value as AnyBodyCon prints it.
struct DumpValue {
    enum class Kind {
        Number,  ///< 42.0
        String,  ///< "text" or 'text'
        Array,   ///< {1.0, 2.0} or {{...}, {...}}, nested to any depth
        Folder,  ///< {...}: the members follow as their own dumps
        Text,    ///< anything else (kept verbatim)
    };
    Kind kind = Kind::Text;
    double number = 0;
    std::string text;                ///< String: its content; Text: the verbatim value
    std::vector<std::size_t> shape;  ///< Array: e.g. {3} or {3, 3}
    std::vector<double> data;        ///< Array: the numbers in row-major order
};

struct LogEntry {
    std::string name;     ///< the key: the printed name, or the renamed-output name
    std::string printed;  ///< the name as printed (differs from `name` when renamed)
    DumpValue value;
    std::int64_t line = 0;  ///< 1-based line of the value in the log
    std::string command;    ///< the macro command that printed it ("" when none came before)
};

struct ConsoleLog {
    std::string file;
    std::string version;                ///< "8. 2. 0. 13700 (64-bit version)" when the banner has it
    std::vector<std::string> commands;  ///< every `#### Macro command > ...`, in order
    std::vector<LogEntry> values;       ///< every dumped/printed `name = value;`, in order
    std::vector<std::string> errors;    ///< lines starting ERROR or "Model loading skipped"
    std::vector<std::string> warnings;  ///< lines starting WARNING
    std::vector<std::string> notices;   ///< lines starting NOTICE

    /// The last value of that name (a later dump of the same name wins, as in AnyPyTools).
    const LogEntry* find(const std::string& name) const;
};

/// Parses an AnyBodyCon console log. A value is a line `Name = value;` after
/// the banner; values may go on over following lines until the ';' that ends
/// them. The renamed-output convention: a line `#### ANYPYTOOLS RENAME
/// OUTPUT: New name` names the values of the next dump: its first value is
/// stored as "New name" and the folder members that follow as "New
/// name.Member...". Throws InputError (file:line) for a value that starts
/// with '{' and never closes, or an array whose rows differ in length.
ConsoleLog parse_anybodycon_log(std::string_view text, const std::string& file);

/// AnyOutputFile: the text table an AnyBody study writes.
struct OutputFile {
    std::string file;
    std::string study, operation;
    std::vector<std::pair<std::string, std::string>> constants;  ///< name = value, verbatim
    std::vector<std::string> columns;                            ///< full model names, col0 first
    std::size_t rows = 0;
    std::vector<double> data;  ///< rows x columns, row-major
};
/// Parses an AnyOutputFile (the "---- AnyBody Output File ----" header with
/// Study/Operation, the Constants and Variables sections and the data rows,
/// whose separator the SepSign constant gives: ',' by default). Column names
/// come from the Variables section (the header line of names may be cut
/// short, as AnyBody does). Throws InputError for a row with the wrong
/// number of fields or a field that is not a number (file:line:column).
OutputFile parse_any_output_file(std::string_view text, const std::string& file);

/// One entry of an .anydata.h5 file.
struct H5Entry {
    std::string path;        ///< model path (the CompleteName attribute), e.g. Main.MyStudy.Output.Model.Femur.r
    std::string h5_path;     ///< e.g. /Output/Model/Femur/r
    std::string class_name;  ///< AnyOutputFloat, AnyFolder, AnyRefObject, ...
    bool dataset = false;
    std::vector<std::size_t> shape;  ///< datasets: dimensions (empty = scalar)
    std::string ref_target;          ///< AnyRefObject: the model path it points to
};

struct H5Results {
    std::string file;
    std::string study_output;      ///< CompleteName of /Output, e.g. Main.MyStudy.Output
    std::vector<H5Entry> entries;  ///< every group and dataset below /, in name order
};
/// Opens an .anydata.h5 file (HDF5) and lists its entries. Throws InputError
/// naming the file when it is not HDF5 or has no /Output group.
H5Results read_anydata_h5_index(const std::string& path);

/// A numeric array read from any of the three.
struct Series {
    std::string path;                ///< the model path it was found under
    std::string resolved;            ///< where the data really is (after references), same as path otherwise
    std::vector<std::size_t> shape;  ///< empty = scalar
    std::vector<double> data;        ///< row-major
    std::size_t rows() const { return shape.empty() ? 1 : shape[0]; }
    std::size_t columns() const;  ///< product of the dimensions after the first
};

/// Reads one dataset of an .anydata.h5 by model path (Main.MyStudy.Output.X,
/// or relative to the study output: Output.X or X), by HDF5 path (/Output/X)
/// or through AnyRefObject references (a path that goes through a reference
/// is followed to its target). Throws InputError naming the file and path
/// when there is no such series (with the closest names).
Series read_anydata_h5_series(const H5Results& index, const std::string& path);

/// What a results file is, by its first bytes.
enum class ResultsKind { ConsoleLog, OutputFile, AnyDataH5 };
ResultsKind sniff_results_kind(std::string_view head);
const char* to_string(ResultsKind k);

/// A results file of any of the kinds, as series.
struct ResultsFile {
    std::string file;
    ResultsKind kind = ResultsKind::ConsoleLog;
    std::optional<ConsoleLog> log;
    std::optional<OutputFile> output;
    std::optional<H5Results> h5;

    struct Item {
        std::string path;
        std::string type;  ///< e.g. "AnyOutputFloat", "number", "array", "folder", "column", "ref"
        std::vector<std::size_t> shape;
        std::string note;  ///< e.g. "-> target" for references, a string's value
    };
    /// Everything it holds, in file order (h5: name order).
    std::vector<Item> list() const;
    /// One numeric series. Throws InputError naming the file and path.
    Series series(const std::string& path) const;
    /// The time axis when the file has one (h5: Output.Abscissa.t; output
    /// file: a column named ...t), else nullopt.
    std::optional<Series> time() const;
};
ResultsFile open_results(const std::string& path);

/// A CSV of series side by side: `step` (0-based), `t` when a time axis of
/// the same length is given, then one column per element (path, path[i],
/// path[i][j], ...). Numbers in shortest round-trip form; a shorter series
/// leaves its cells empty.
std::string format_series_csv(const std::vector<Series>& series, const Series* time);

}  // namespace rosemotion
