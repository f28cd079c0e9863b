// Reading what AnyBody gives back: the real AnyBodyCon log, AnyBody output
// file and saved study output (.anydata.h5) of the corpus (AnyPyTools'
// test data), checked against independent readings of the same files (a
// line-by-line regex scan, a plain CSV split, and Debian's h5dump/h5ls), and
// the `anybody results` command.
#include "test_util.hpp"

#include "anybody/anybody_results.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

using namespace rosemotion;
using testutil::run;
namespace fs = std::filesystem;

namespace {

const std::string kLog = testutil::data("corpus/anybody/anybodycon_output.txt");
const std::string kOutputFile = testutil::data("corpus/anybody/any_output_file.txt");
const std::string kH5 = testutil::data("corpus/anybody/test.anydata.h5");

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> v;
    std::istringstream in(text);
    std::string l;
    while (std::getline(in, l)) {
        if (!l.empty() && l.back() == '\r') l.pop_back();
        v.push_back(l);
    }
    return v;
}

// Numbers in "(i): a, b, c," lines of h5dump's DATA block.
std::vector<double> h5dump_values(const std::string& dataset) {
    auto r = run({"h5dump", "-d", dataset, "-m", "%.17g", kH5});
    REQUIRE_MESSAGE(r.exit_code == 0, "h5dump (Debian hdf5-tools, installed by scripts/setup.sh) failed: " << r.err);
    std::vector<double> v;
    bool in_data = false;
    for (const auto& l : lines_of(r.out)) {
        if (l.find("DATA {") != std::string::npos) {
            in_data = true;
            continue;
        }
        if (!in_data) continue;
        if (l.find('}') != std::string::npos && l.find('(') == std::string::npos) break;
        auto colon = l.find("):");
        std::string rest = colon == std::string::npos ? l : l.substr(colon + 2);
        std::istringstream in(rest);
        std::string tok;
        while (std::getline(in, tok, ',')) {
            tok = std::regex_replace(tok, std::regex(R"(^\s+|\s+$)"), "");
            if (!tok.empty()) v.push_back(std::stod(tok));
        }
    }
    return v;
}

}  // namespace

TEST_CASE("anybody results: the AnyBodyCon log gives every value it holds") {
    ConsoleLog log = parse_anybodycon_log(read_file(kLog), kLog);
    CHECK(log.version == "8. 2. 0. 13700 (64-bit version)");
    CHECK(log.errors.empty());
    CHECK(log.warnings.empty());

    // Independent count: every "name = value;" line that is not a command echo.
    std::regex dump(R"(^([A-Za-z_][\w.]*) = (.*);\s*$)");
    std::vector<std::string> printed;
    int commands = 0;
    for (const auto& l : lines_of(read_file(kLog))) {
        if (l.rfind("#### Macro command > ", 0) == 0) ++commands;
        std::smatch m;
        if (std::regex_match(l, m, dump)) printed.push_back(m[1]);
    }
    CHECK(static_cast<int>(log.commands.size()) == commands);
    REQUIRE(log.values.size() == printed.size());
    for (std::size_t i = 0; i < printed.size(); ++i) CHECK(log.values[i].printed == printed[i]);

    // The values, as output-model.any (the model the log came from) defines them.
    auto num = [&](const char* name) {
        const LogEntry* e = log.find(name);
        REQUIRE_MESSAGE(e, name);
        REQUIRE(e->value.kind == DumpValue::Kind::Number);
        return e->value.number;
    };
    CHECK(num("Main.MyOutput") == 42.0);
    CHECK(num("pi") == doctest::Approx(M_PI).epsilon(1e-16));
    CHECK(num("Renamed with spaces") == 100.0);  // renamed output: Main.SomeOldName
    CHECK(log.find("Main.SomeOldName") == nullptr);
    CHECK(num("Main.SubFolder.SubOutput") == 42.0);
    CHECK(num("ReNamedSubFolder.SubOutput") == 42.0);  // the folder renamed, its member follows
    CHECK(log.find("ReNamedSubFolder")->value.kind == DumpValue::Kind::Folder);
    CHECK(log.find("Main.SubFolder")->value.kind == DumpValue::Kind::Folder);
    CHECK(num("number") == 123.0);
    const LogEntry* v = log.find("Main.MyOutput2");
    REQUIRE(v);
    CHECK(v->value.shape == std::vector<std::size_t>{3});
    CHECK(v->value.data == std::vector<double>{1, 2, 3});
    const LogEntry* m = log.find("Main.SomeMatrix");
    REQUIRE(m);
    CHECK(m->value.shape == std::vector<std::size_t>{3, 3});
    CHECK(m->value.data == std::vector<double>{1, 2, 1, 3, 0, 1, -1, 4, -1});
    CHECK(log.find("array")->value.data == std::vector<double>{1, 2, 3});
    CHECK(log.find("hello")->value.kind == DumpValue::Kind::String);
    CHECK(log.find("hello")->value.text == "world");
    CHECK(m->command == "print Main.SomeMatrix");
}

TEST_CASE("anybody results: log values over several lines, errors, warnings, broken values") {
    std::string text =
        "AnyBody Console Application\n"
        "#### Macro command > classoperation Main.Study.Output.Abscissa.t \"Dump\"\n"
        "Main.Study.Output.Abscissa.t = {0.0, 0.1, 0.2,\n  0.3, 0.4};\n"
        "#### Macro command > classoperation Main.Study.Output.M \"Dump\"\n"
        "Main.Study.Output.M = {{1.0, 2.0},\n  {3.0, 4.0},\r\n  {5.0, 6.0}};\r\n"
        "WARNING(OBJ.MCH.KIN6): Kinematic tolerance not met\n"
        "ERROR(OBJ.MCH.KIN3) : Main.any(12) : Kinematic analysis failed in time step 3\n"
        "Model loading skipped\n"
        "Main.Name = \"a;b\";\n"
        "Main.Empty = {};\n";
    ConsoleLog log = parse_anybodycon_log(text, "mem.log");
    REQUIRE(log.find("Main.Study.Output.Abscissa.t"));
    CHECK(log.find("Main.Study.Output.Abscissa.t")->value.data == std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4});
    CHECK(log.find("Main.Study.Output.M")->value.shape == std::vector<std::size_t>{3, 2});
    CHECK(log.find("Main.Study.Output.M")->line == 6);
    CHECK(log.find("Main.Name")->value.text == "a;b");
    CHECK(log.find("Main.Empty")->value.kind == DumpValue::Kind::Array);
    CHECK(log.errors.size() == 2);
    CHECK(log.warnings.size() == 1);

    CHECK_THROWS_WITH_AS(parse_anybodycon_log("Main.X = {1, 2,\n3\n", "bad.log"), doctest::Contains("bad.log:1:"),
                         InputError);
    CHECK_THROWS_WITH_AS(parse_anybodycon_log("Main.X = {{1, 2}, {3}};\n", "ragged.log"),
                         doctest::Contains("ragged.log:1:1: array rows of different lengths"), InputError);
    CHECK_THROWS_AS(parse_anybodycon_log("Main.X = {1, {2, 3}};\n", "mixed.log"), InputError);
    ConsoleLog deep = parse_anybodycon_log("Main.T = {{{1, 2}, {3, 4}}, {{5, 6}, {7, 8}}};\n", "deep.log");
    CHECK(deep.find("Main.T")->value.shape == std::vector<std::size_t>{2, 2, 2});
    CHECK(deep.find("Main.T")->value.data == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8});
}

TEST_CASE("anybody results: the AnyBody output file, against a plain CSV reading") {
    OutputFile f = parse_any_output_file(read_file(kOutputFile), kOutputFile);
    CHECK(f.study == "Main.Studies.ElbowExtension");
    CHECK(f.operation == "Main.Studies.ElbowExtension.ParameterStudy");
    CHECK(f.constants.size() == 14);
    CHECK(f.constants[4].second == "\"%22.15e\"");
    REQUIRE(f.columns.size() == 12);
    CHECK(f.columns[11] == "Main.Studies.ElbowExtension.Outputfile.Strength");

    // Independent: every line that starts with a digit or '-' is a data row.
    std::vector<std::vector<double>> rows;
    for (const auto& l : lines_of(read_file(kOutputFile))) {
        if (l.empty() || l.rfind("--", 0) == 0 || !(std::isdigit(static_cast<unsigned char>(l[0])) || l[0] == '-'))
            continue;
        std::vector<double> r;
        std::istringstream in(l);
        std::string tok;
        while (std::getline(in, tok, ',')) r.push_back(std::stod(tok));
        rows.push_back(r);
    }
    REQUIRE(f.rows == rows.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
        REQUIRE(rows[r].size() == 12);
        for (std::size_t c = 0; c < 12; ++c) CHECK(f.data[r * 12 + c] == rows[r][c]);
    }

    std::string bad = read_file(kOutputFile);
    bad.replace(bad.rfind("2.342040066981840e+001"), 22, "2.34204006698184xe+001");
    CHECK_THROWS_WITH_AS(parse_any_output_file(bad, "bad.txt"), doctest::Contains("bad.txt:"), InputError);
    std::string short_row = read_file(kOutputFile);
    short_row.erase(short_row.rfind(','));
    CHECK_THROWS_WITH_AS(parse_any_output_file(short_row, "short.txt"),
                         doctest::Contains("expected 12 values on a row, found 11"), InputError);
}

TEST_CASE("anybody results: every dataset of the .anydata.h5 equals h5dump's reading") {
    H5Results h5 = read_anydata_h5_index(kH5);
    CHECK(h5.study_output == "Main.MyStudy.Output");
    // h5ls names the same datasets.
    auto ls = run({"h5ls", "-r", kH5});
    REQUIRE_MESSAGE(ls.exit_code == 0, ls.err);
    std::size_t ls_datasets = 0;
    for (const auto& l : lines_of(ls.out)) ls_datasets += l.find(" Dataset ") != std::string::npos;
    std::size_t datasets = 0;
    for (const auto& e : h5.entries) datasets += e.dataset;
    CHECK(datasets == ls_datasets);
    CHECK(datasets > 200);

    std::size_t values = 0;
    for (const auto& e : h5.entries) {
        if (!e.dataset) continue;
        Series s = read_anydata_h5_series(h5, e.path);
        std::vector<double> ref = h5dump_values(e.h5_path);
        INFO(e.path);
        REQUIRE(s.data.size() == ref.size());
        for (std::size_t i = 0; i < ref.size(); ++i) CHECK(s.data[i] == ref[i]);
        values += ref.size();
    }
    MESSAGE(datasets << " datasets, " << values << " values equal to h5dump's");

    // Names: model path, relative to the study output, HDF5 path, and through references.
    Series r = read_anydata_h5_series(h5, "Model.Femur.r");
    CHECK(r.shape == std::vector<std::size_t>{100, 3});
    CHECK(read_anydata_h5_series(h5, "/Output/Model/Femur/r").data == r.data);
    CHECK(read_anydata_h5_series(h5, "Output.Model.Femur.r").data == r.data);
    Series via_ref = read_anydata_h5_series(h5, "Main.MyStudy.Output.Model.EllipsDist1.f1.r");
    CHECK(via_ref.resolved == "Main.MyStudy.Output.Model.Femur.CondyleOri.Focus1.r");
    CHECK(via_ref.data == read_anydata_h5_series(h5, "Model.Femur.CondyleOri.Focus1.r").data);
    CHECK_THROWS_WITH_AS(read_anydata_h5_series(h5, "Model.Femur.rr"),
                         doctest::Contains("no series \"Model.Femur.rr\""), InputError);
    CHECK_THROWS_WITH_AS(read_anydata_h5_series(h5, "Model.Femur"), doctest::Contains("is a folder"), InputError);
}

TEST_CASE("anybody results: damaged and wrong files give clear errors") {
    std::string dir = testutil::scratch_dir("anybody-results-bad");
    std::string bytes = read_file(kH5);
    std::string cut = dir + "/cut.anydata.h5";
    write_file_atomic(cut, std::string_view(bytes).substr(0, bytes.size() / 3));
    CHECK_THROWS_WITH_AS(open_results(cut), doctest::Contains(cut.c_str()), InputError);
    std::string zeros = dir + "/zeros.anydata.h5";
    write_file_atomic(zeros, std::string(4096, '\0'));
    CHECK_THROWS_WITH_AS(open_results(zeros), doctest::Contains("not a text file"), InputError);
    CHECK_THROWS_WITH_AS(open_results(dir + "/missing.h5"), doctest::Contains("missing.h5"), InputError);
}

TEST_CASE("cli: anybody results lists and extracts series from all three kinds") {
    auto r = run({testutil::exe(), "anybody", "results", kH5});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("Main.MyStudy.Output.Model.Femur.r ") != std::string::npos);
    CHECK(r.out.find("-> Main.MyStudy.Output.Model.Femur.CondyleOri.Focus1") != std::string::npos);

    std::string dir = testutil::scratch_dir("anybody-results-cli");
    std::string csv = dir + "/femur.csv";
    r = run({testutil::exe(), "anybody", "results", kH5, "--series", "Model.Femur.r", "Ekin", "--csv", csv});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    auto lines = lines_of(read_file(csv));
    REQUIRE(lines.size() == 101);
    CHECK(lines[0] == "step,t,Model.Femur.r[0],Model.Femur.r[1],Model.Femur.r[2],Ekin");
    H5Results h5 = read_anydata_h5_index(kH5);
    Series t = read_anydata_h5_series(h5, "Abscissa.t"), fr = read_anydata_h5_series(h5, "Model.Femur.r"),
           ek = read_anydata_h5_series(h5, "Ekin");
    for (int i : {0, 1, 50, 99}) {
        std::vector<double> cells;
        std::istringstream in(lines[static_cast<std::size_t>(i) + 1]);
        std::string tok;
        while (std::getline(in, tok, ',')) cells.push_back(std::stod(tok));
        REQUIRE(cells.size() == 6);
        CHECK(cells[0] == i);
        CHECK(cells[1] == t.data[static_cast<std::size_t>(i)]);  // shortest round trip: exact
        CHECK(cells[2] == fr.data[static_cast<std::size_t>(i) * 3]);
        CHECK(cells[4] == fr.data[static_cast<std::size_t>(i) * 3 + 2]);
        CHECK(cells[5] == ek.data[static_cast<std::size_t>(i)]);
    }

    r = run({testutil::exe(), "anybody", "results", kLog, "--series", "Main.SomeMatrix"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out == "step,Main.SomeMatrix[0],Main.SomeMatrix[1],Main.SomeMatrix[2]\n0,1,2,1\n1,3,0,1\n2,-1,4,-1\n");
    r = run({testutil::exe(), "anybody", "results", kOutputFile, "--series", "Outputfile.ElbowFlexion", "--csv", csv});
    REQUIRE(r.exit_code == 0);
    CHECK(lines_of(read_file(csv)).size() == 28);
    r = run({testutil::exe(), "anybody", "results", kLog});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("Renamed with spaces") != std::string::npos);

    // Bad names and files: exit 2, the file named, nothing written.
    fs::remove(csv);
    r = run({testutil::exe(), "anybody", "results", kH5, "--series", "Model.Femur.q", "--csv", csv});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find(kH5) != std::string::npos);
    CHECK(r.err.find("no series \"Model.Femur.q\"") != std::string::npos);
    CHECK(!fs::exists(csv));
    r = run({testutil::exe(), "anybody", "results", kLog, "--series", "hello"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("is a string, not numbers") != std::string::npos);
}
