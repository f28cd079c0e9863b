// A reader of AnyScript data files that keeps every statement and comment,
// so a file can be changed and written back (docs/anyscript.md 11).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace rosemotion {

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
    std::vector<std::string> spelling;  ///< Vector, Number, DesignVar: the source text of each number
    std::vector<std::vector<double>> rows;
    std::vector<std::string> refs;
    bool transposed = false;  ///< a `'` after the braces
    std::string raw;          ///< Raw: the value text between the operator and ';'
};

/// One item of a file, in file order.
struct AnyItem {
    enum class Kind {
        Comment,       ///< `// ...` (without the line end) or `/* ... */`
        Preprocessor,  ///< `#include ...` etc., to the end of the line
        Statement,     ///< `[Type] Name = value;` or any other `...;`
    };
    Kind kind = Kind::Statement;
    std::string leading;  ///< white space before the item, verbatim (the first item's also holds a UTF-8 BOM)
    std::string text;     ///< the item's source text, verbatim (a statement up to and with its ';')
    std::int64_t line = 0, column = 0;  ///< 1-based position of the item's first character
    // Statements of the form `[Type] Name op value;` (otherwise name is empty
    // and value is Raw with the whole statement):
    std::string type;  ///< "AnyVector", "AnyMatrix", "AnyVar", ... or "" for an assignment
    std::string name;  ///< possibly dotted, e.g. Main.Study.nStep
    std::string op;    ///< "=" or "??="
    AnyValue value;
    std::vector<std::string> inner_comments;  ///< comments inside the statement, verbatim
    bool modified = false;                    ///< format_anyscript regenerates the statement instead of `text`

    bool is_vector() const { return kind == Kind::Statement && value.kind == AnyValue::Kind::Vector; }
    /// Replaces a vector's values by these spellings (each a number) and marks
    /// the statement modified.
    void set_vector(std::vector<std::string> spellings);
};

struct AnyScriptModel {
    std::string file;
    std::vector<AnyItem> items;
    std::string trailing;  ///< white space after the last item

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

}  // namespace rosemotion
