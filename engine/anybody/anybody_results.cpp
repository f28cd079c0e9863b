#include "anybody/anybody_results.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstring>
#include <functional>

namespace rosemotion {

namespace {

std::string_view trim(std::string_view s) {
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
    return s;
}

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

bool starts_with_nocase(std::string_view s, std::string_view p) {
    if (s.size() < p.size()) return false;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[i])) != std::tolower(static_cast<unsigned char>(p[i])))
            return false;
    return true;
}

// A whole number token (fast_float-free: std::from_chars handles AnyBody's
// 3-digit exponents such as 2.5e+001).
bool parse_number(std::string_view s, double& out) {
    s = trim(s);
    if (s.empty()) return false;
    if (s.front() == '+') s.remove_prefix(1);
    auto r = std::from_chars(s.data(), s.data() + s.size(), out);
    return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// Lines of a text with their 1-based numbers; CR LF and lone CR are line ends.
struct Line {
    std::string_view text;
    std::int64_t number;
};
std::vector<Line> split_lines(std::string_view text) {
    std::vector<Line> lines;
    std::size_t start = 0;
    std::int64_t n = 1;
    if (starts_with(text, "\xEF\xBB\xBF")) start = 3;
    for (std::size_t i = start; i <= text.size(); ++i) {
        if (i == text.size() || text[i] == '\n' || text[i] == '\r') {
            if (i == text.size() && start == i) break;
            lines.push_back({text.substr(start, i - start), n++});
            if (i < text.size() && text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
            start = i + 1;
        }
    }
    return lines;
}

bool is_name_char(char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '[' || c == ']';
}

// "Name = rest" with Name an AnyScript path; returns false otherwise.
bool split_assignment(std::string_view line, std::string_view& name, std::string_view& rest) {
    if (line.empty() || !(std::isalpha(static_cast<unsigned char>(line[0])) || line[0] == '_')) return false;
    std::size_t i = 0;
    while (i < line.size() && is_name_char(line[i])) ++i;
    name = line.substr(0, i);
    std::size_t j = i;
    while (j < line.size() && line[j] == ' ') ++j;
    if (j >= line.size() || line[j] != '=' || j == i) return false;
    if (j + 1 < line.size() && line[j + 1] == '=') return false;
    rest = line.substr(j + 1);
    return true;
}

// Finds the ';' that closes a value (outside quotes and braces), scanning
// text appended piece by piece: each byte is looked at once, so a value that
// goes on over many lines costs its length, not its length squared.
struct ValueScan {
    std::size_t depth = 0;                     // braces open (a '}' at depth 0 is kept as text)
    char quote = 0;                            // the quote character while inside a string
    std::size_t scanned = 0;                   // bytes of the value looked at so far
    std::size_t end = std::string_view::npos;  // offset of the closing ';'

    /// Looks at the bytes of `v` not yet scanned; true once the value closes.
    bool feed(std::string_view v) {
        for (; end == std::string_view::npos && scanned < v.size(); ++scanned) {
            char c = v[scanned];
            if (quote) {
                if (c == quote) quote = 0;
                continue;
            }
            if (c == '"' || c == '\'')
                quote = c;
            else if (c == '{')
                ++depth;
            else if (c == '}')
                depth -= depth > 0 ? 1 : 0;
            else if (c == ';' && depth == 0)
                end = scanned;
        }
        return end != std::string_view::npos;
    }
    /// Inside braces or a string: the value goes on on the next line.
    bool open() const { return depth > 0 || quote != 0; }
};

// Parses {a, b, {c, d}} into shape + data; false when not purely numeric.
// shape[d] is the element count at depth d (kUnset until the first array of
// that depth closes); a count that differs, or numbers at two depths, is ragged.
constexpr std::size_t kUnset = static_cast<std::size_t>(-1);
/// Deepest array nesting read (AnyBody dumps are matrices: 2 or 3 levels);
/// deeper text is refused with its line instead of recursing without bound.
constexpr std::size_t kMaxArrayDepth = 64;
bool parse_array(std::string_view s, std::size_t& pos, std::vector<std::size_t>& shape, std::vector<double>& data,
                 std::size_t depth, std::size_t& leaf_depth, bool& ragged) {
    auto skip = [&] {
        while (pos < s.size() && std::isspace(static_cast<unsigned char>(s[pos]))) ++pos;
    };
    skip();
    if (pos >= s.size() || s[pos] != '{') return false;
    ++pos;
    if (shape.size() <= depth) shape.resize(depth + 1, kUnset);
    std::size_t count = 0;
    skip();
    if (pos < s.size() && s[pos] == '}') {
        ++pos;
    } else {
        for (;;) {
            skip();
            if (pos < s.size() && s[pos] == '{') {
                if (depth + 1 >= kMaxArrayDepth) {
                    leaf_depth = kMaxArrayDepth;  // tells the caller why
                    return false;
                }
                if (!parse_array(s, pos, shape, data, depth + 1, leaf_depth, ragged)) return false;
            } else {
                if (leaf_depth == kUnset) leaf_depth = depth;
                if (leaf_depth != depth) ragged = true;
                std::size_t b = pos;
                while (pos < s.size() && s[pos] != ',' && s[pos] != '}') ++pos;
                double x;
                if (!parse_number(s.substr(b, pos - b), x)) return false;
                data.push_back(x);
            }
            ++count;
            skip();
            if (pos < s.size() && s[pos] == ',') {
                ++pos;
                continue;
            }
            if (pos < s.size() && s[pos] == '}') {
                ++pos;
                break;
            }
            return false;
        }
    }
    if (shape[depth] == kUnset)
        shape[depth] = count;
    else if (shape[depth] != count)
        ragged = true;
    return true;
}

DumpValue parse_dump_value(std::string_view v, const std::string& file, std::int64_t line) {
    DumpValue d;
    v = trim(v);
    d.text = std::string(v);
    if (v == "{...}") {
        d.kind = DumpValue::Kind::Folder;
        d.text.clear();
        return d;
    }
    if (v.size() >= 2 && (v.front() == '"' || v.front() == '\'') && v.back() == v.front()) {
        d.kind = DumpValue::Kind::String;
        d.text = std::string(v.substr(1, v.size() - 2));
        return d;
    }
    if (!v.empty() && v.front() == '{') {
        std::size_t pos = 0;
        bool ragged = false;
        std::size_t leaf_depth = kUnset;
        std::vector<std::size_t> shape;
        std::vector<double> data;
        bool parsed = parse_array(v, pos, shape, data, 0, leaf_depth, ragged);
        if (!parsed && leaf_depth == kMaxArrayDepth)
            throw InputError(file,
                             "array nested deeper than " + std::to_string(kMaxArrayDepth) + " levels in a dumped value",
                             line, 1);
        if (parsed && trim(v.substr(pos)).empty()) {
            // {} and {{}, {}}: the deeper levels of an empty array have no count.
            for (auto& dim : shape)
                if (dim == kUnset) dim = 0;
            std::size_t n = 1;
            for (auto dim : shape) n *= dim;
            if (n != data.size()) ragged = true;
            if (ragged) throw InputError(file, "array rows of different lengths in a dumped value", line, 1);
            d.kind = DumpValue::Kind::Array;
            d.shape = std::move(shape);
            d.data = std::move(data);
        }
        return d;  // not numeric (names, strings): kept as Text
    }
    double x;
    if (parse_number(v, x)) {
        d.kind = DumpValue::Kind::Number;
        d.number = x;
    }
    return d;
}

}  // namespace

const LogEntry* ConsoleLog::find(const std::string& name) const {
    for (auto it = values.rbegin(); it != values.rend(); ++it)
        if (it->name == name) return &*it;
    return nullptr;
}

ConsoleLog parse_anybodycon_log(std::string_view text, const std::string& file) {
    ConsoleLog log;
    log.file = file;
    const auto lines = split_lines(text);
    static constexpr std::string_view kCommand = "#### Macro command > ";
    static constexpr std::string_view kRename = "#### ANYPYTOOLS RENAME OUTPUT: ";
    std::string pending_rename, rename_to, rename_from, command;
    bool renaming = false;
    for (std::size_t i = 0; i < lines.size(); ++i) {
        std::string_view l = lines[i].text;
        std::string_view t = trim(l);
        if (starts_with(t, "AnyBodyCon.exe version")) {
            auto c = t.find(':');
            if (c != std::string_view::npos) log.version = std::string(trim(t.substr(c + 1)));
            continue;
        }
        if (starts_with(l, kCommand)) {
            command = std::string(trim(l.substr(kCommand.size())));
            log.commands.push_back(command);
            renaming = false;
            // A rename applies to the values of the next dump.
            if (!pending_rename.empty() && command.find("\"Dump\"") != std::string::npos) {
                renaming = true;
                rename_to = pending_rename;
                rename_from.clear();
                pending_rename.clear();
            }
            continue;
        }
        if (starts_with(l, kRename)) {
            pending_rename = std::string(trim(l.substr(kRename.size())));
            continue;
        }
        if (starts_with_nocase(t, "ERROR") || starts_with_nocase(t, "Model loading skipped")) {
            log.errors.emplace_back(t);
            continue;
        }
        if (starts_with_nocase(t, "WARNING")) {
            log.warnings.emplace_back(t);
            continue;
        }
        if (starts_with_nocase(t, "NOTICE")) {
            log.notices.emplace_back(t);
            continue;
        }
        std::string_view name, rest;
        if (!split_assignment(l, name, rest)) continue;
        // The value may go on over the following lines, but only while a
        // brace or a string is open at the end of a line: a line such as
        // "a = 1" without ';' is free text, not the start of a value, and
        // must not make the reader scan the rest of the log for each such line.
        std::string value(rest);
        std::size_t j = i;
        ValueScan scan;
        scan.feed(value);
        const bool continues = scan.end == std::string::npos && scan.open();
        while (continues && scan.end == std::string::npos && j + 1 < lines.size() &&
               !starts_with(lines[j + 1].text, "####")) {
            ++j;
            value += "\n";
            value += lines[j].text;
            scan.feed(value);
        }
        const std::size_t end = scan.end;
        if (end == std::string::npos) {
            if (continues)
                throw InputError(file,
                                 "the value of " + std::string(name) + " never closes (no '" +
                                     (scan.quote ? std::string(1, scan.quote) : std::string("}")) + ";')",
                                 lines[i].number, static_cast<std::int64_t>(name.size() + 4));
            continue;  // a line with '=' that is not a value (free text)
        }
        if (!trim(std::string_view(value).substr(end + 1)).empty()) continue;  // "a = b; more" is not a dump
        LogEntry e;
        e.printed = std::string(name);
        e.name = e.printed;
        if (renaming) {
            if (rename_from.empty()) {
                rename_from = e.printed;
                e.name = rename_to;
            } else if (starts_with(e.printed, rename_from + ".")) {
                e.name = rename_to + e.printed.substr(rename_from.size());
            }
        }
        e.value = parse_dump_value(std::string_view(value).substr(0, end), file, lines[i].number);
        e.line = lines[i].number;
        e.command = command;
        log.values.push_back(std::move(e));
        i = j;
    }
    return log;
}

OutputFile parse_any_output_file(std::string_view text, const std::string& file) {
    OutputFile f;
    f.file = file;
    const auto lines = split_lines(text);
    if (lines.empty() || !starts_with(trim(lines[0].text), "---- AnyBody Output File"))
        throw InputError(file, "not an AnyBody output file (expected \"---- AnyBody Output File\" on the first line)",
                         1, 1);
    enum { Header, Constants, Variables, Data } section = Header;
    std::string sep = ",";
    std::size_t i = 1;
    for (; i < lines.size(); ++i) {
        std::string_view t = trim(lines[i].text);
        if (section != Data && starts_with(t, "----")) {
            if (section == Variables) {
                section = Data;
                ++i;
                break;
            }
            continue;
        }
        if (starts_with(t, "Study:")) {
            f.study = std::string(trim(t.substr(6)));
        } else if (starts_with(t, "Operation:")) {
            f.operation = std::string(trim(t.substr(10)));
        } else if (starts_with(t, "Constants")) {
            section = Constants;
        } else if (starts_with(t, "Variables")) {
            section = Variables;
        } else if (section == Constants && !t.empty()) {
            auto eq = t.find(" = ");
            std::string n, v;
            if (eq == std::string_view::npos) {
                auto e2 = t.find('=');
                n = std::string(trim(t.substr(0, e2)));
                v = e2 == std::string_view::npos ? "" : std::string(trim(t.substr(e2 + 1)));
            } else {
                n = std::string(trim(t.substr(0, eq)));
                v = std::string(trim(t.substr(eq + 3)));
            }
            if (n.size() > 8 && n.compare(n.size() - 8, 8, ".SepSign") == 0 && v.size() >= 2 && v.front() == '"')
                sep = v.substr(1, v.size() - 2);
            f.constants.emplace_back(n, v);
        } else if (section == Variables && !t.empty()) {
            // "col3  Main.Study.X"
            std::size_t sp = 0;
            while (sp < t.size() && !std::isspace(static_cast<unsigned char>(t[sp]))) ++sp;
            std::string_view col = t.substr(0, sp);
            if (!starts_with(col, "col"))
                throw InputError(file, "expected \"colN  Name\" in the Variables section", lines[i].number, 1);
            f.columns.emplace_back(trim(t.substr(sp)));
        }
    }
    if (section != Data)
        throw InputError(file, "no data section (the Variables section does not end with a ---- line)",
                         lines.empty() ? 1 : lines.back().number, 1);
    if (f.columns.empty()) throw InputError(file, "no columns in the Variables section");
    if (sep.empty()) sep = ",";
    bool header_seen = false;
    for (; i < lines.size(); ++i) {
        std::string_view t = trim(lines[i].text);
        if (t.empty()) continue;
        std::vector<std::string_view> fields;
        std::size_t s = 0;
        for (;;) {
            std::size_t e = t.find(sep, s);
            fields.push_back(t.substr(s, e == std::string_view::npos ? std::string_view::npos : e - s));
            if (e == std::string_view::npos) break;
            s = e + sep.size();
        }
        if (fields.size() > f.columns.size() && trim(fields.back()).empty()) fields.pop_back();  // a trailing separator
        double x;
        if (!header_seen && !parse_number(fields[0], x)) {
            header_seen = true;  // the line of column names (AnyBody may cut it short)
            continue;
        }
        if (fields.size() != f.columns.size())
            throw InputError(file,
                             "expected " + std::to_string(f.columns.size()) + " values on a row, found " +
                                 std::to_string(fields.size()),
                             lines[i].number, 1);
        for (const auto& fld : fields) {
            if (!parse_number(fld, x))
                throw InputError(file, "expected a number, found \"" + std::string(trim(fld)) + "\"", lines[i].number,
                                 static_cast<std::int64_t>(fld.data() - lines[i].text.data()) + 1);
            f.data.push_back(x);
        }
        ++f.rows;
    }
    return f;
}

std::size_t Series::columns() const {
    std::size_t n = 1;
    for (std::size_t k = 1; k < shape.size(); ++k) n *= shape[k];
    return n;
}

ResultsKind sniff_results_kind(std::string_view head) {
    if (starts_with(head, "\x89HDF\r\n\x1a\n")) return ResultsKind::AnyDataH5;
    std::string_view h = head;
    if (starts_with(h, "\xEF\xBB\xBF")) h.remove_prefix(3);
    if (starts_with(trim(h), "---- AnyBody Output File")) return ResultsKind::OutputFile;
    return ResultsKind::ConsoleLog;
}

const char* to_string(ResultsKind k) {
    switch (k) {
        case ResultsKind::ConsoleLog:
            return "AnyBodyCon console log";
        case ResultsKind::OutputFile:
            return "AnyBody output file";
        case ResultsKind::AnyDataH5:
            return "AnyBody study output (.anydata.h5)";
    }
    return "?";
}

ResultsFile open_results(const std::string& path) {
    ResultsFile r;
    r.file = path;
    // HDF5 files can be large: sniff the first bytes only.
    std::string head;
    {
        FILE* f = std::fopen(path.c_str(), "rb");
        if (!f) throw InputError(path, std::string("cannot open: ") + std::strerror(errno));
        char buf[64];
        std::size_t n = std::fread(buf, 1, sizeof buf, f);
        std::fclose(f);
        head.assign(buf, n);
    }
    r.kind = sniff_results_kind(head);
    switch (r.kind) {
        case ResultsKind::AnyDataH5:
            r.h5 = read_anydata_h5_index(path);
            break;
        case ResultsKind::OutputFile:
            r.output = parse_any_output_file(read_file(path), path);
            break;
        case ResultsKind::ConsoleLog: {
            std::string text = read_file(path);
            if (text.find('\0') != std::string::npos)
                throw InputError(path,
                                 "not a text file (an AnyBodyCon log, an AnyBody output file or an .anydata.h5 "
                                 "was expected)");
            r.log = parse_anybodycon_log(text, path);
            break;
        }
    }
    return r;
}

namespace {
const char* kind_name(DumpValue::Kind k) {
    switch (k) {
        case DumpValue::Kind::Number:
            return "number";
        case DumpValue::Kind::String:
            return "string";
        case DumpValue::Kind::Array:
            return "array";
        case DumpValue::Kind::Folder:
            return "folder";
        case DumpValue::Kind::Text:
            return "text";
    }
    return "?";
}

std::vector<std::string> closest(const std::vector<std::string>& names, const std::string& want) {
    std::string last = want.substr(want.find_last_of("./") == std::string::npos ? 0 : want.find_last_of("./") + 1);
    std::vector<std::string> out;
    for (const auto& n : names) {
        if (out.size() >= 5) break;
        if (n.size() >= last.size() && n.compare(n.size() - last.size(), last.size(), last) == 0) out.push_back(n);
    }
    return out;
}

std::string closest_note(const std::vector<std::string>& names, const std::string& want) {
    auto c = closest(names, want);
    if (c.empty()) return " (`anybody results FILE --list` lists what it holds)";
    std::string s = " (did you mean ";
    for (std::size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + c[i];
    return s + "?)";
}
}  // namespace

std::vector<ResultsFile::Item> ResultsFile::list() const {
    std::vector<Item> items;
    if (log) {
        for (const auto& e : log->values) {
            Item it{e.name, kind_name(e.value.kind), e.value.shape, {}};
            if (e.value.kind == DumpValue::Kind::String || e.value.kind == DumpValue::Kind::Text)
                it.note = e.value.text;
            if (e.name != e.printed) it.note = "printed as " + e.printed;
            items.push_back(std::move(it));
        }
    } else if (output) {
        for (const auto& c : output->columns) items.push_back({c, "column", {output->rows}, {}});
    } else if (h5) {
        for (const auto& e : h5->entries) {
            Item it{e.path, e.class_name, e.shape, {}};
            if (!e.ref_target.empty()) it.note = "-> " + e.ref_target;
            if (!e.dataset && e.ref_target.empty()) it.note = "folder";
            items.push_back(std::move(it));
        }
    }
    return items;
}

Series ResultsFile::series(const std::string& path) const {
    if (h5) return read_anydata_h5_series(*h5, path);
    Series s;
    s.path = path;
    s.resolved = path;
    if (output) {
        for (std::size_t c = 0; c < output->columns.size(); ++c) {
            const std::string& n = output->columns[c];
            bool hit =
                n == path || (n.size() > path.size() && n.compare(n.size() - path.size(), path.size(), path) == 0 &&
                              n[n.size() - path.size() - 1] == '.');
            if (!hit) continue;
            s.resolved = n;
            s.shape = {output->rows};
            for (std::size_t r = 0; r < output->rows; ++r)
                s.data.push_back(output->data[r * output->columns.size() + c]);
            return s;
        }
        throw InputError(file, "no column \"" + path + "\"" + closest_note(output->columns, path));
    }
    std::vector<std::string> names;
    for (const auto& e : log->values) names.push_back(e.name);
    const LogEntry* e = log->find(path);
    if (!e) throw InputError(file, "no value \"" + path + "\"" + closest_note(names, path));
    if (e->value.kind == DumpValue::Kind::Number) {
        s.data = {e->value.number};
    } else if (e->value.kind == DumpValue::Kind::Array) {
        s.shape = e->value.shape;
        s.data = e->value.data;
    } else {
        throw InputError(file, "\"" + path + "\" is a " + kind_name(e->value.kind) + ", not numbers", e->line, 1);
    }
    return s;
}

std::optional<Series> ResultsFile::time() const {
    if (h5) {
        for (const auto& e : h5->entries)
            if (e.dataset && e.h5_path == "/Output/Abscissa/t") return read_anydata_h5_series(*h5, e.h5_path);
        return std::nullopt;
    }
    if (output) {
        for (const auto& c : output->columns)
            if (c == "t" || (c.size() > 2 && c.compare(c.size() - 2, 2, ".t") == 0)) return series(c);
    }
    return std::nullopt;
}

namespace {
void append_number(std::string& out, double x) {
    char buf[32];
    auto r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
}
}  // namespace

std::string format_series_csv(const std::vector<Series>& series, const Series* time) {
    std::size_t rows = 0;
    for (const auto& s : series) rows = std::max(rows, s.rows());
    bool with_time = time && time->rows() == rows && time->columns() == 1;
    std::string out = "step";
    if (with_time) out += ",t";
    for (const auto& s : series) {
        std::size_t cols = s.columns();
        std::vector<std::size_t> idx(s.shape.size() > 1 ? s.shape.size() - 1 : 0, 0);
        for (std::size_t c = 0; c < cols; ++c) {
            out += ',';
            std::string name = s.path;
            for (std::size_t k = 0; k < idx.size(); ++k) name += "[" + std::to_string(idx[k]) + "]";
            bool quote = name.find_first_of(",\"\n") != std::string::npos;
            if (quote) {
                out += '"';
                for (char ch : name) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
                out += '"';
            } else {
                out += name;
            }
            for (std::size_t k = idx.size(); k-- > 0;) {
                if (++idx[k] < s.shape[k + 1]) break;
                idx[k] = 0;
            }
        }
    }
    out += '\n';
    for (std::size_t r = 0; r < rows; ++r) {
        out += std::to_string(r);
        if (with_time) {
            out += ',';
            append_number(out, time->data[r]);
        }
        for (const auto& s : series) {
            std::size_t cols = s.columns();
            for (std::size_t c = 0; c < cols; ++c) {
                out += ',';
                if (r < s.rows()) append_number(out, s.data[r * cols + c]);
            }
        }
        out += '\n';
    }
    return out;
}

}  // namespace rosemotion
