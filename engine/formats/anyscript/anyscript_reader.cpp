// AnyBody interpolation files: the AnyScript data-file reader (a tokenizer
// and a statement parser that keeps every item verbatim), the formatter of
// a model, and the frame cut of a folder of interpolation files.
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_writer.hpp"

#include "util/error.hpp"
#include "util/io_util.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace rosemotion {

namespace {

enum class Tok { Ident, Number, String, Punct };

struct Token {
    Tok kind;
    std::size_t begin, end;  // byte offsets into the text
    std::string_view text;
    bool is(std::string_view p) const { return kind == Tok::Punct && text == p; }
};

// Types whose value is data (a number, a vector, a matrix): their statements
// are checked strictly (no ';' inside brackets, no juxtaposed operands).
bool is_data_type(std::string_view t) {
    static const char* const kTypes[] = {"AnyVar", "AnyVector", "AnyMatrix",   "AnyVec3",     "AnyMat33", "AnyFloat",
                                         "AnyInt", "AnyIntVar", "AnyIntArray", "AnyFloatVar", "AnyString"};
    for (auto* k : kTypes)
        if (t == k) return true;
    return false;
}

bool ident_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }
bool digit(char c) { return c >= '0' && c <= '9'; }

std::string quote(std::string_view t) { return "'" + std::string(t) + "'"; }

class Parser {
public:
    Parser(std::string_view text, const std::string& file) : s_(text), file_(file) {
        line_starts_.push_back(0);
        for (std::size_t i = 0; i < s_.size(); ++i)
            if (s_[i] == '\n') line_starts_.push_back(i + 1);
    }

    AnyScriptModel run() {
        AnyScriptModel m;
        m.file = file_;
        std::size_t pos = 0;
        std::string bom;
        if (s_.size() >= 3 && s_.substr(0, 3) == "\xEF\xBB\xBF") {
            bom = std::string(s_.substr(0, 3));
            pos = 3;
        }
        for (;;) {
            std::size_t ws = pos;
            while (pos < s_.size() && is_space(s_[pos])) ++pos;
            std::string leading = bom + std::string(s_.substr(ws, pos - ws));
            bom.clear();
            if (pos >= s_.size()) {
                m.trailing = leading;
                break;
            }
            AnyItem item;
            item.leading = std::move(leading);
            auto loc = where(pos);
            item.line = loc.line;
            item.column = loc.column;
            std::size_t start = pos;
            if (starts(pos, "//") || starts(pos, "/*")) {
                item.kind = AnyItem::Kind::Comment;
                pos = skip_comment(pos);
            } else if (s_[pos] == '#') {
                item.kind = AnyItem::Kind::Preprocessor;
                while (pos < s_.size() && s_[pos] != '\n') {
                    if (s_[pos] == '\\' && pos + 1 < s_.size() && s_[pos + 1] == '\n') ++pos;
                    ++pos;
                }
                while (pos > start && s_[pos - 1] == '\r') --pos;
            } else {
                item.kind = AnyItem::Kind::Statement;
                pos = statement(pos, item);
            }
            item.text = std::string(s_.substr(start, pos - start));
            m.items.push_back(std::move(item));
        }
        return m;
    }

private:
    std::string_view s_;
    const std::string& file_;
    std::vector<std::size_t> line_starts_;

    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
    bool starts(std::size_t pos, std::string_view p) const { return s_.substr(pos, p.size()) == p; }

    TextLocation where(std::size_t pos) const {
        auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), pos);
        std::size_t ls = *(it - 1);
        return {static_cast<std::int64_t>(it - line_starts_.begin()), static_cast<std::int64_t>(pos - ls + 1)};
    }
    [[noreturn]] void fail(std::size_t pos, const std::string& msg) const {
        auto l = where(pos);
        throw InputError(file_, msg, l.line, l.column);
    }

    // A comment starting at pos; returns the offset after it (a line comment
    // ends before its line end).
    std::size_t skip_comment(std::size_t pos) const {
        if (starts(pos, "//")) {
            std::size_t e = s_.find('\n', pos);
            if (e == std::string_view::npos) e = s_.size();
            while (e > pos && s_[e - 1] == '\r') --e;
            return e;
        }
        std::size_t e = s_.find("*/", pos + 2);
        if (e == std::string_view::npos) fail(pos, "expected '*/' to close this comment before the end of the file");
        return e + 2;
    }

    std::string describe(const Token& t) const {
        if (t.kind == Tok::Number) return "the number " + std::string(t.text);
        if (t.kind == Tok::String) return "a string";
        return quote(t.text);
    }

    // Lexes one token at pos (no white space or comment there).
    Token lex(std::size_t pos) const {
        char c = s_[pos];
        std::size_t e = pos;
        Tok kind = Tok::Punct;
        if (ident_start(c)) {
            while (e < s_.size() && ident_char(s_[e])) ++e;
            kind = Tok::Ident;
        } else if (digit(c) ||
                   (c == '.' && pos + 1 < s_.size() && digit(s_[pos + 1]) && (pos == 0 || !ident_char(s_[pos - 1])))) {
            while (e < s_.size() && digit(s_[e])) ++e;
            if (e < s_.size() && s_[e] == '.') {
                ++e;
                while (e < s_.size() && digit(s_[e])) ++e;
            }
            if (e < s_.size() && (s_[e] == 'e' || s_[e] == 'E')) {
                std::size_t k = e + 1;
                if (k < s_.size() && (s_[k] == '+' || s_[k] == '-')) ++k;
                if (k < s_.size() && digit(s_[k])) {
                    e = k;
                    while (e < s_.size() && digit(s_[e])) ++e;
                }
            }
            kind = Tok::Number;
        } else if (c == '"') {
            e = pos + 1;
            while (e < s_.size() && s_[e] != '"' && s_[e] != '\n') e += s_[e] == '\\' ? 2 : 1;
            if (e >= s_.size() || s_[e] != '"') fail(pos, "expected '\"' to close this string on its line");
            ++e;
            kind = Tok::String;
        } else if (starts(pos, "?\?=")) {
            e = pos + 3;
        } else if (starts(pos, "==") || starts(pos, "!=") || starts(pos, "<=") || starts(pos, ">=") ||
                   starts(pos, "&&") || starts(pos, "||")) {
            e = pos + 2;
        } else if (std::string_view("=;,{}()[]'+-*/^.<>!&|?:%").find(c) != std::string_view::npos) {
            e = pos + 1;
        } else {
            std::string shown = static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f
                                    ? "byte " + std::to_string(static_cast<unsigned char>(c))
                                    : quote(std::string_view(&s_[pos], 1));
            fail(pos, "expected a name, a number or an operator, found " + shown);
        }
        return {kind, pos, e, s_.substr(pos, e - pos)};
    }

    static bool operand_end(const Token& t) {
        return t.kind != Tok::Punct || t.is(")") || t.is("}") || t.is("]") || t.is("'");
    }
    static bool operand_start(const Token& t) { return t.kind != Tok::Punct || t.is("{"); }

    // Reads a statement's tokens up to its ';' at depth 0, then interprets
    // them. Returns the offset after the ';'.
    std::size_t statement(std::size_t pos, AnyItem& item) {
        std::vector<Token> toks;
        struct Open {
            char c;
            std::size_t pos;
        };
        std::vector<Open> stack;
        bool strict = false;
        for (;;) {
            while (pos < s_.size()) {
                if (is_space(s_[pos])) {
                    ++pos;
                } else if (starts(pos, "//") || starts(pos, "/*")) {
                    std::size_t e = skip_comment(pos);
                    item.inner_comments.emplace_back(s_.substr(pos, e - pos));
                    pos = e;
                } else {
                    break;
                }
            }
            if (pos >= s_.size()) {
                if (!stack.empty())
                    fail(stack.back().pos, std::string("expected '") +
                                               (stack.back().c == '{'   ? '}'
                                                : stack.back().c == '(' ? ')'
                                                                        : ']') +
                                               "' to close this '" + stack.back().c + "' before the end of the file");
                fail(toks.back().end, "expected ';' after this statement, found the end of the file");
            }
            Token t = lex(pos);
            pos = t.end;
            if (toks.size() == 1 && toks[0].kind == Tok::Ident && is_data_type(toks[0].text)) strict = true;
            if (t.is("{") || t.is("(") || t.is("[")) {
                // Far beyond any real model (matrices nest 2 levels); bounds
                // the work of the value checks and any nested reading.
                constexpr std::size_t kMaxDepth = 64;
                if (stack.size() >= kMaxDepth)
                    fail(t.begin, "expected at most " + std::to_string(kMaxDepth) +
                                      " nested brackets in a statement, found " + quote(t.text) + " at level " +
                                      std::to_string(stack.size() + 1));
                stack.push_back({t.text[0], t.begin});
            } else if (t.is("}") || t.is(")") || t.is("]")) {
                char want = t.is("}") ? '{' : t.is(")") ? '(' : '[';
                if (stack.empty()) {
                    if (toks.empty()) fail(t.begin, "expected a statement, found " + quote(t.text));
                    fail(t.begin, "expected ';' after this statement, found " + quote(t.text));
                }
                if (stack.back().c != want) {
                    auto l = where(stack.back().pos);
                    fail(t.begin, std::string("expected '") +
                                      (stack.back().c == '{'   ? '}'
                                       : stack.back().c == '(' ? ')'
                                                               : ']') +
                                      "' to close the '" + stack.back().c + "' at line " + std::to_string(l.line) +
                                      ", column " + std::to_string(l.column) + ", found " + quote(t.text));
                }
                stack.pop_back();
            } else if (t.is(";")) {
                if (stack.empty()) {
                    if (toks.empty()) fail(t.begin, "expected a statement before ';'");
                    toks.push_back(t);
                    break;
                }
                if (strict || stack.back().c != '{') {
                    auto l = where(stack.back().pos);
                    fail(t.begin, std::string("expected '") +
                                      (stack.back().c == '{'   ? '}'
                                       : stack.back().c == '(' ? ')'
                                                               : ']') +
                                      "' to close the '" + stack.back().c + "' at line " + std::to_string(l.line) +
                                      ", column " + std::to_string(l.column) + ", found ';'");
                }
            }
            toks.push_back(t);
        }
        interpret(toks, item, strict);
        return pos;
    }

    double number(const Token& t, bool negative) const {
        double v = 0;
        auto r = std::from_chars(t.text.data(), t.text.data() + t.text.size(), v);
        if (r.ec != std::errc() || r.ptr != t.text.data() + t.text.size() || !std::isfinite(v))
            fail(t.begin, "expected a finite number, found " + std::string(t.text));
        return negative ? -v : v;
    }

    // Cursor over the value tokens [i, end).
    struct Cur {
        const std::vector<Token>& t;
        std::size_t i, end;
        bool at(std::string_view p) const { return i < end && t[i].is(p); }
        bool done() const { return i >= end; }
    };

    // [sign] Number at the cursor.
    bool signed_number(Cur& c, double& v, std::string& spelling) const {
        std::size_t k = c.i;
        bool neg = false;
        if (k < c.end && (c.t[k].is("-") || c.t[k].is("+"))) {
            neg = c.t[k].is("-");
            ++k;
        }
        if (k >= c.end || c.t[k].kind != Tok::Number) return false;
        v = number(c.t[k], neg);
        spelling = (neg ? "-" : "") + std::string(c.t[k].text);
        c.i = k + 1;
        return true;
    }
    bool dotted_name(Cur& c, std::string& name) const {
        if (c.done() || c.t[c.i].kind != Tok::Ident) return false;
        name = std::string(c.t[c.i++].text);
        while (c.i + 1 < c.end && c.t[c.i].is(".") && c.t[c.i + 1].kind == Tok::Ident) {
            name += "." + std::string(c.t[c.i + 1].text);
            c.i += 2;
        }
        return true;
    }

    // Tries the structured value forms; false leaves the value Raw.
    bool structured(Cur c, AnyValue& v) const {
        double x;
        std::string sp;
        if (signed_number(c, x, sp)) {
            if (!c.done()) return false;
            v.kind = AnyValue::Kind::Number;
            v.numbers = {x};
            v.spelling = {sp};
            return true;
        }
        if (c.i + 1 < c.end && c.t[c.i].kind == Tok::Ident && c.t[c.i].text == "DesignVar" && c.t[c.i + 1].is("(")) {
            c.i += 2;
            if (!signed_number(c, x, sp) || !c.at(")")) return false;
            ++c.i;
            if (!c.done()) return false;
            v.kind = AnyValue::Kind::DesignVar;
            v.numbers = {x};
            v.spelling = {sp};
            return true;
        }
        if (!c.at("{")) return false;
        ++c.i;
        AnyValue out;
        if (c.at("}")) {
            out.kind = AnyValue::Kind::Vector;
            ++c.i;
        } else if (c.at("{")) {
            out.kind = AnyValue::Kind::Rows;
            std::size_t first_len = 0;
            for (;;) {
                if (!c.at("{")) return false;
                std::size_t row_pos = c.t[c.i].begin;
                ++c.i;
                std::vector<double> row;
                while (!c.at("}")) {
                    if (!signed_number(c, x, sp)) return false;
                    row.push_back(x);
                    if (c.at(","))
                        ++c.i;
                    else if (!c.at("}"))
                        return false;
                }
                ++c.i;
                if (out.rows.empty())
                    first_len = row.size();
                else if (row.size() != first_len)
                    fail(row_pos, "expected " + std::to_string(first_len) +
                                      " values in this row (as in the first row), found " + std::to_string(row.size()));
                out.rows.push_back(std::move(row));
                if (c.at(","))
                    ++c.i;
                else if (c.at("}"))
                    break;
                else
                    return false;
            }
            ++c.i;
        } else if (!c.done() && c.t[c.i].kind == Tok::Ident) {
            out.kind = AnyValue::Kind::References;
            for (;;) {
                std::string n;
                if (!dotted_name(c, n)) return false;
                out.refs.push_back(n);
                if (c.at(","))
                    ++c.i;
                else if (c.at("}"))
                    break;
                else
                    return false;
            }
            ++c.i;
        } else {
            out.kind = AnyValue::Kind::Vector;
            for (;;) {
                if (!signed_number(c, x, sp)) return false;
                out.numbers.push_back(x);
                out.spelling.push_back(sp);
                if (c.at(","))
                    ++c.i;
                else if (c.at("}"))
                    break;
                else
                    return false;
            }
            ++c.i;
        }
        if (c.at("'")) {
            out.transposed = true;
            ++c.i;
        }
        if (!c.done()) return false;
        v = std::move(out);
        return true;
    }

    // Generic checks of a value: no juxtaposed operands (at depth 0, and at
    // every depth when strict), no empty list element.
    void check_expression(const std::vector<Token>& t, std::size_t b, std::size_t e, bool strict,
                          const std::string& name) const {
        std::vector<char> stack;
        for (std::size_t i = b; i < e; ++i) {
            const Token& k = t[i];
            if (i > b && (strict || stack.empty()) && operand_end(t[i - 1]) && operand_start(k)) {
                bool call = t[i - 1].kind == Tok::Ident && k.is("(");
                if (!call) {
                    if (stack.empty())
                        fail(t[i - 1].end, "expected ';' after the value of " + name + ", found " + describe(k));
                    char o = stack.back();
                    fail(k.begin, std::string("expected ',' or '") +
                                      (o == '{'   ? '}'
                                       : o == '(' ? ')'
                                                  : ']') +
                                      "' before " + describe(k));
                }
            }
            if (k.is(",") || k.is("}") || k.is(")") || k.is("]")) {
                bool empty_close = i > b && ((k.is("}") && t[i - 1].is("{")) || (k.is(")") && t[i - 1].is("(")));
                if (!empty_close &&
                    (i == b || t[i - 1].is(",") || t[i - 1].is("{") || t[i - 1].is("(") || t[i - 1].is("[")))
                    fail(k.begin, "expected a value before " + quote(k.text));
            }
            if (k.is("{") || k.is("(") || k.is("[")) stack.push_back(k.text[0]);
            if ((k.is("}") || k.is(")") || k.is("]")) && !stack.empty()) stack.pop_back();
            if (k.is("=") && stack.empty()) fail(k.begin, "expected ';' after the value of " + name + ", found '='");
        }
        if (e > b) {
            const Token& last = t[e - 1];
            if (last.kind == Tok::Punct && !operand_end(last))
                fail(last.begin, "expected a value after " + quote(last.text));
        } else {
            fail(t[b - 1].end, "expected a value after " + quote(t[b - 1].text));
        }
    }

    void interpret(const std::vector<Token>& t, AnyItem& item, bool strict) const {
        const std::size_t semi = t.size() - 1;
        Cur c{t, 0, semi};
        std::string type, name;
        if (t.size() >= 3 && t[0].kind == Tok::Ident && t[1].kind == Tok::Ident) {
            type = std::string(t[0].text);
            c.i = 1;
        }
        std::size_t name_at = c.i;
        if (type.empty() && strict)
            fail(t[1].begin, "expected a name after " + std::string(t[0].text) + ", found " + describe(t[1]));
        bool named = dotted_name(c, name);
        if (!named || !(c.at("=") || c.at("?\?="))) {
            if (strict) {
                if (!named) fail(t[name_at].begin, "expected a name after " + type + ", found " + describe(t[name_at]));
                fail(c.i < semi ? t[c.i].begin : t[c.i - 1].end,
                     "expected '=' after " + type + " " + name + ", found " + describe(t[c.i]));
            }
            item.value.kind = AnyValue::Kind::Raw;
            item.value.raw = item_text(t, 0, semi);
            return;
        }
        item.type = type;
        item.name = name;
        item.op = std::string(t[c.i].text);
        ++c.i;
        check_expression(t, c.i, semi, strict, name);
        if (!structured(c, item.value)) {
            item.value = AnyValue{};
            item.value.kind = AnyValue::Kind::Raw;
            item.value.raw = item_text(t, c.i, semi);
        }
    }

    std::string item_text(const std::vector<Token>& t, std::size_t b, std::size_t e) const {
        if (b >= e) return {};
        return std::string(s_.substr(t[b].begin, t[e - 1].end - t[b].begin));
    }
};

}  // namespace

void AnyItem::set_vector(std::vector<std::string> spellings) {
    value.kind = AnyValue::Kind::Vector;
    value.numbers.clear();
    for (auto& s : spellings) {
        double v = 0;
        const char* b = s.data();
        if (!s.empty() && s[0] == '+') ++b;
        auto r = std::from_chars(b, s.data() + s.size(), v);
        if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
            throw std::invalid_argument("not a number: " + s);
        value.numbers.push_back(v);
    }
    value.spelling = std::move(spellings);
    modified = true;
}

const AnyItem* AnyScriptModel::find(const std::string& name) const {
    for (auto& i : items)
        if (i.kind == AnyItem::Kind::Statement && i.name == name) return &i;
    return nullptr;
}
AnyItem* AnyScriptModel::find(const std::string& name) {
    return const_cast<AnyItem*>(static_cast<const AnyScriptModel*>(this)->find(name));
}
std::vector<const AnyItem*> AnyScriptModel::vectors() const {
    std::vector<const AnyItem*> v;
    for (auto& i : items)
        if (i.is_vector()) v.push_back(&i);
    return v;
}

AnyScriptModel parse_anyscript(std::string_view text, const std::string& file) { return Parser(text, file).run(); }

AnyScriptModel read_anyscript(const std::string& path) { return parse_anyscript(read_file(path), path); }

std::string format_vector_statement(const std::string& type, const std::string& name, const std::string& op,
                                    const std::vector<std::string>& spellings) {
    std::string s = type.empty() ? name : type + " " + name;
    s += " " + op + " {";
    if (spellings.empty()) return s + "};";
    constexpr std::size_t kPerLine = 10;
    for (std::size_t i = 0; i < spellings.size(); ++i) {
        if (i % kPerLine == 0)
            s += "\n  ";
        else
            s += ' ';
        s += spellings[i];
        if (i + 1 < spellings.size()) s += ',';
    }
    s += "\n};";
    return s;
}

std::string format_anyscript(const AnyScriptModel& model) {
    bool crlf = model.trailing.find("\r\n") != std::string::npos;
    for (auto& i : model.items) crlf = crlf || i.leading.find("\r\n") != std::string::npos;
    std::string out;
    for (auto& i : model.items) {
        out += i.leading;
        if (!i.modified) {
            out += i.text;
            continue;
        }
        std::string gen;
        for (auto& c : i.inner_comments) gen += c + "\n";
        gen += format_vector_statement(i.type, i.name, i.op.empty() ? "=" : i.op, i.value.spelling);
        if (i.value.transposed) gen.insert(gen.size() - 1, "'");
        if (crlf) {
            std::string g;
            for (char ch : gen) {
                if (ch == '\n') g += '\r';
                g += ch;
            }
            gen = std::move(g);
        }
        out += gen;
    }
    out += model.trailing;
    return out;
}

}  // namespace rosemotion
