#include "anybody/anybody_run.hpp"

#include "util/process.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include <unistd.h>

namespace fs = std::filesystem;

namespace rosemotion {

namespace {

struct OpName {
    AnyBodyOp op;
    const char* name;
};
constexpr OpName kOps[] = {
    {AnyBodyOp::Load, "load"},
    {AnyBodyOp::InitialConditions, "initial-conditions"},
    {AnyBodyOp::Kinematics, "kinematics"},
    {AnyBodyOp::InverseDynamics, "inverse-dynamics"},
    {AnyBodyOp::Dump, "dump"},
    {AnyBodyOp::SaveH5, "save-h5"},
    {AnyBodyOp::Replay, "replay"},
};

std::string trim(const std::string& s) {
    std::size_t a = 0, b = s.size();
    while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
    while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
    return s.substr(a, b - a);
}

bool has(const std::vector<AnyBodyOp>& ops, AnyBodyOp op) { return std::find(ops.begin(), ops.end(), op) != ops.end(); }

}  // namespace

const char* to_string(AnyBodyOp op) {
    for (const auto& o : kOps)
        if (o.op == op) return o.name;
    return "?";
}

std::vector<AnyBodyOp> default_anybody_ops() {
    return {AnyBodyOp::Load,       AnyBodyOp::InitialConditions,
            AnyBodyOp::Kinematics, AnyBodyOp::InverseDynamics,
            AnyBodyOp::Dump,       AnyBodyOp::SaveH5};
}

std::vector<AnyBodyOp> parse_anybody_ops(const std::string& list) {
    std::vector<AnyBodyOp> seen;
    std::size_t start = 0;
    while (start <= list.size()) {
        std::size_t end = list.find(',', start);
        if (end == std::string::npos) end = list.size();
        std::string name = trim(list.substr(start, end - start));
        start = end + 1;
        if (name.empty()) continue;
        const OpName* hit = nullptr;
        for (const auto& o : kOps)
            if (name == o.name) hit = &o;
        if (!hit) {
            std::string all;
            for (const auto& o : kOps) all += std::string(all.empty() ? "" : ",") + o.name;
            throw std::invalid_argument("unknown operation \"" + name + "\" (known: " + all + ")");
        }
        if (has(seen, hit->op)) throw std::invalid_argument("operation \"" + name + "\" given twice");
        seen.push_back(hit->op);
    }
    if (seen.empty()) throw std::invalid_argument("no operation given");
    if (!has(seen, AnyBodyOp::Load))
        throw std::invalid_argument("the operations must include load (AnyBodyCon starts without a model)");
    std::vector<AnyBodyOp> ordered;
    for (const auto& o : kOps)
        if (has(seen, o.op)) ordered.push_back(o.op);
    return ordered;
}

std::string macro_quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string format_run_macro(const MacroOptions& o) {
    std::string m;
    auto line = [&](const std::string& s) { m += s + "\n"; };
    if (has(o.ops, AnyBodyOp::Load)) line("load " + macro_quote(o.main_file));
    auto operation = [&](const char* name) {
        line("operation " + o.study + "." + name);
        line("run");
    };
    if (has(o.ops, AnyBodyOp::InitialConditions)) operation("InitialConditions");
    if (has(o.ops, AnyBodyOp::Kinematics)) operation("Kinematics");
    if (has(o.ops, AnyBodyOp::InverseDynamics)) operation("InverseDynamics");
    if (has(o.ops, AnyBodyOp::Dump)) {
        line("classoperation " + o.study + ".Output.JointAngleOutputs \"Dump\"");
        line("classoperation " + o.study + ".nStep \"Dump\"");
        line("classoperation Main.HumanModel.Mannequin.Posture.Right \"Dump\"");
    }
    if (has(o.ops, AnyBodyOp::SaveH5))
        line("classoperation " + o.study + ".Output \"Save data\" --type=\"Deep\" --file=" + macro_quote(o.output_h5));
    line("exit");
    return m;
}

std::string format_replay_macro(const MacroOptions& o) {
    std::string m;
    m += "load " + macro_quote(o.main_file) + "\n";
    m += "classoperation " + o.study + ".Output \"Load data\" --file=" + macro_quote(o.output_h5) + "\n";
    m += "operation " + o.study + ".ReplayKinematics\n";
    m += "run\n";
    return m;
}

namespace {

std::size_t skip_space(const std::string& text, std::size_t j) {
    while (j < text.size() && std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    return j;
}

// Scans a number [+-]digits[.digits][e[+-]digits] at j; returns its end or npos.
std::size_t number_end(const std::string& text, std::size_t j) {
    std::size_t k = j;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
    std::size_t digits = k;
    while (k < text.size() && (std::isdigit(static_cast<unsigned char>(text[k])) || text[k] == '.')) ++k;
    if (k == digits) return std::string::npos;
    if (k < text.size() && (text[k] == 'e' || text[k] == 'E')) {
        std::size_t e = k + 1;
        if (e < text.size() && (text[e] == '+' || text[e] == '-')) ++e;
        std::size_t ed = e;
        while (e < text.size() && std::isdigit(static_cast<unsigned char>(text[e]))) ++e;
        if (e > ed) k = e;
    }
    return k;
}

// The value of an `nStep = ...;` statement whose right-hand side starts at v:
// a number or DesignVar(number), then ';'. True with the number's span.
bool nstep_value(const std::string& text, std::size_t v, std::size_t& value_begin, std::size_t& value_end) {
    std::size_t num = v;
    if (text.compare(v, 9, "DesignVar") == 0) {
        std::size_t p = skip_space(text, v + 9);
        if (p >= text.size() || text[p] != '(') return false;
        num = skip_space(text, p + 1);
    }
    const std::size_t ne = number_end(text, num);
    if (ne == std::string::npos) return false;
    std::size_t semi = skip_space(text, ne);
    if (num != v) {  // DesignVar( ... )
        if (semi >= text.size() || text[semi] != ')') return false;
        semi = skip_space(text, semi + 1);
    }
    if (semi >= text.size() || text[semi] != ';') return false;
    value_begin = num;
    value_end = ne;
    return true;
}

}  // namespace

NStepRewrite rewrite_nstep(const std::string& text, long n) {
    NStepRewrite r;
    const std::string value = std::to_string(n);
    std::string& out = r.text;
    out.reserve(text.size() + 16);
    std::size_t i = 0;
    int line = 1;
    auto is_ident = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    auto skip_ws = [&](std::size_t j) { return skip_space(text, j); };
    while (i < text.size()) {
        char c = text[i];
        if (c == '\n') ++line;
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '/') {
            std::size_t e = text.find('\n', i);
            if (e == std::string::npos) e = text.size();
            out.append(text, i, e - i);
            i = e;
            continue;
        }
        if (c == '/' && i + 1 < text.size() && text[i + 1] == '*') {
            std::size_t e = text.find("*/", i + 2);
            e = e == std::string::npos ? text.size() : e + 2;
            line += static_cast<int>(
                std::count(text.begin() + static_cast<long>(i), text.begin() + static_cast<long>(e), '\n'));
            out.append(text, i, e - i);
            i = e;
            continue;
        }
        if (c == '"') {
            std::size_t e = i + 1;
            while (e < text.size() && text[e] != '"' && text[e] != '\n') e += (text[e] == '\\' ? 2 : 1);
            e = std::min(text.size(), e + 1);
            out.append(text, i, e - i);
            i = e;
            continue;
        }
        if (c == 'n' && text.compare(i, 5, "nStep") == 0 && (i == 0 || !is_ident(text[i - 1])) &&
            (i + 5 >= text.size() || !is_ident(text[i + 5]))) {
            std::size_t j = skip_ws(i + 5);
            if (j < text.size() && text[j] == '=') {
                std::size_t value_begin = 0, value_end = 0;
                const bool stmt = nstep_value(text, skip_ws(j + 1), value_begin, value_end);
                if (stmt) {
                    out.append(text, i, value_begin - i);
                    out += value;
                    // Line breaks between nStep and the value count too.
                    line += static_cast<int>(std::count(text.begin() + static_cast<long>(i),
                                                        text.begin() + static_cast<long>(value_begin), '\n'));
                    r.lines.push_back(line);
                    ++r.count;
                    i = value_end;
                    continue;
                }
            }
        }
        out += c;
        ++i;
    }
    return r;
}

namespace {

bool executable(const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}
bool is_exe_name(const std::string& p) {
    if (p.size() < 4) return false;
    std::string e = p.substr(p.size() - 4);
    std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return e == ".exe";
}

AnyBodyCon make_con(const std::string& path, const std::string& by) {
    AnyBodyCon c;
    c.path = fs::absolute(path).lexically_normal().string();
    c.found_by = by;
    if (is_exe_name(path)) {
        std::string wine = find_in_path("wine");
        if (wine.empty())
            throw std::runtime_error(path + " (" + by +
                                     ") is a Windows program and wine is not installed (Debian "
                                     "package wine) to run it");
        c.launcher = {wine};
    }
    return c;
}

}  // namespace

std::optional<AnyBodyCon> find_anybodycon(const std::string& configured, std::vector<std::string>* searched) {
    auto note = [&](const std::string& s) {
        if (searched) searched->push_back(s);
    };
    auto check_configured = [&](const std::string& p, const std::string& by) -> AnyBodyCon {
        std::error_code ec;
        if (!fs::exists(p, ec)) throw std::runtime_error(by + " " + p + ": no such file");
        if (fs::is_directory(p, ec)) {
            for (const char* name : {"AnyBodyCon.exe", "AnyBodyCon", "anybodycon"}) {
                fs::path cand = fs::path(p) / name;
                if (fs::exists(cand, ec) && (is_exe_name(cand.string()) || executable(cand)))
                    return make_con(cand.string(), by);
            }
            throw std::runtime_error(by + " " + p + ": a folder without AnyBodyCon.exe or AnyBodyCon in it");
        }
        if (!is_exe_name(p) && !executable(p)) throw std::runtime_error(by + " " + p + ": not an executable file");
        return make_con(p, by);
    };
    if (!configured.empty()) return check_configured(configured, "--anybodycon");
    note("--anybodycon (not given)");
    if (const char* env = std::getenv("ROSEMOTION_ANYBODYCON"); env && *env)
        return check_configured(env, "ROSEMOTION_ANYBODYCON");
    note("$ROSEMOTION_ANYBODYCON (not set)");
    for (const char* name : {"AnyBodyCon", "anybodycon", "AnyBodyCon.exe"}) {
        std::string p = find_in_path(name);
        if (!p.empty()) return make_con(p, "PATH");
    }
    note("AnyBodyCon, anybodycon, AnyBodyCon.exe in PATH");
    std::vector<fs::path> prefixes;
    if (const char* wp = std::getenv("WINEPREFIX"); wp && *wp) prefixes.emplace_back(wp);
    if (const char* home = std::getenv("HOME"); home && *home) prefixes.push_back(fs::path(home) / ".wine");
    for (const auto& prefix : prefixes) {
        fs::path base = prefix / "drive_c" / "Program Files" / "AnyBody Technology";
        note((base / "*" / "AnyBodyCon.exe").string());
        std::error_code ec;
        if (!fs::is_directory(base, ec)) continue;
        std::vector<fs::path> found;
        for (const auto& e : fs::directory_iterator(base, ec)) {
            fs::path cand = e.path() / "AnyBodyCon.exe";
            if (fs::is_regular_file(cand, ec)) found.push_back(cand);
        }
        if (!found.empty()) {
            std::sort(found.begin(), found.end());  // "AnyBody.7.4" < "AnyBody.8.0": the newest last
            return make_con(found.back().string(), "Wine prefix " + prefix.string());
        }
    }
    return std::nullopt;
}

ProcessOptions anybodycon_process(const AnyBodyCon& con, const std::string& macro_name, const std::string& model_dir,
                                  double timeout_s) {
    ProcessOptions o;
    o.argv = anybodycon_argv(con, macro_name);
    o.cwd = model_dir;
    o.timeout_s = timeout_s;
    o.merge_stderr = true;
    return o;
}

std::vector<std::string> anybodycon_argv(const AnyBodyCon& con, const std::string& macro_name) {
    std::vector<std::string> argv = con.launcher;
    argv.push_back(con.path);
    argv.insert(argv.end(), {"-m", macro_name, "/deb", "0", "/ni"});
    return argv;
}

std::string describe_anybodycon_exit(int code) {
    if (code == 0) return "finished";
    if (code == 234 || code == -22 || code == 256 - 22)
        return "exit status " + std::to_string(code) + ": no AnyBody licence available";
    return "exit status " + std::to_string(code) + " (failure)";
}

}  // namespace rosemotion
