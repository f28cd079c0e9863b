// Cutting a folder of interpolation files (docs/anyscript.md 2-6).
#include "formats/anyscript/anyscript_cut.hpp"

#include "formats/anyscript/anyscript_reader.hpp"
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

CutResult cut_interpolation_dir(const std::string& dir, int first, int last) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw InputError(dir, "expected a folder of AnyBody interpolation files (*.any)");
    std::vector<std::string> paths;
    for (auto& e : fs::directory_iterator(dir, ec)) {
        std::string n = e.path().filename().string();
        std::string lower = n;
        std::transform(lower.begin(), lower.end(), lower.begin(),
                       [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (n.empty() || n[0] == '.' || lower.size() < 5 || lower.compare(lower.size() - 4, 4, ".any") != 0) continue;
        if (!e.is_regular_file(ec)) continue;
        paths.push_back(e.path().string());
    }
    if (ec) throw InputError(dir, "cannot list the folder: " + ec.message());
    std::sort(paths.begin(), paths.end());
    std::vector<AnyScriptModel> models;
    for (auto& p : paths) {
        AnyScriptModel m = read_anyscript(p);
        for (auto& i : m.items)
            if (i.kind == AnyItem::Kind::Statement && i.type == "AnyVector" && !i.is_vector())
                throw InputError(p, "AnyVector " + i.name + " is not a list of numbers; cannot cut it", i.line,
                                 i.column);
        if (!m.vectors().empty()) models.push_back(std::move(m));
    }
    if (models.empty())
        throw InputError(dir,
                         "no interpolation files here: no *.any file holds an AnyVector (expected Finger1.any .. "
                         "TimeSeries.any as written by rosemotion convert --to anybody)");
    const AnyItem* ts = nullptr;
    const AnyScriptModel* ts_model = nullptr;
    for (auto& m : models)
        for (auto* v : m.vectors())
            if (v->name == "TimeSerie") {
                if (ts)
                    throw InputError(m.file, "a second TimeSerie vector (the first is in " + ts_model->file + ")",
                                     v->line, v->column);
                ts = v;
                ts_model = &m;
            }
    if (!ts) throw InputError(dir, "no TimeSerie vector (TimeSeries.any) among the interpolation files");
    const int n = static_cast<int>(ts->value.numbers.size());
    for (auto& m : models)
        for (auto* v : m.vectors())
            if (static_cast<int>(v->value.numbers.size()) != n)
                throw InputError(m.file,
                                 "AnyVector " + v->name + " has " + std::to_string(v->value.numbers.size()) +
                                     " values but TimeSerie (" + ts_model->file + ":" + std::to_string(ts->line) +
                                     ") has " + std::to_string(n) + ": every vector needs one value per frame",
                                 v->line, v->column);
    const int a = first <= 0 ? 1 : first, b = last <= 0 ? n : last;
    const std::string range = (first > 0 ? std::to_string(first) : "") + ":" + (last > 0 ? std::to_string(last) : "");
    if (a > b || b > n || n < 1)
        throw InputError(dir, "range " + range + " is outside the data: the files hold " + std::to_string(n) +
                                  " frames (1.." + std::to_string(n) + ")");
    if (b - a + 1 < 2)
        throw InputError(
            dir, "range " + range + " keeps one frame; a cut must keep at least 2 (TimeSerie runs from 0 to 1)");
    CutResult res;
    res.frames_before = n;
    res.frames_after = b - a + 1;
    auto times = format_time_serie(res.frames_after, &res.time_decimals);
    std::vector<NamedText> out;
    for (auto& m : models) {
        for (auto& i : m.items) {
            if (!i.is_vector()) continue;
            if (i.name == "TimeSerie") {
                i.set_vector(times);
            } else {
                std::vector<std::string> kept(i.value.spelling.begin() + (a - 1), i.value.spelling.begin() + b);
                i.set_vector(std::move(kept));
            }
        }
        out.push_back({fs::path(m.file).filename().string(), format_anyscript(m)});
        res.files.push_back(m.file);
    }
    write_files_together(dir, out);
    return res;
}

}  // namespace rosemotion
