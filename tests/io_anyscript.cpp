// AnyBody interpolation files: the writer against the golden angles and the
// docs/anyscript.md 2-6 rules, the reader on the real ROSE Motion corpus and on
// hand-written files, the frame cut, all-or-nothing writes, and the CLI.
#include "test_util.hpp"

#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"
#include "formats/bvh/bvh_reader.hpp"
#include "formats/bvh/bvh_writer.hpp"
#include "formats/csv/angles_csv.hpp"
#include "formats/leap/leap_recording.hpp"
#include "solve/angles.hpp"
#include "solve/solver.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <sstream>

using namespace rosemotion;
using testutil::run;
namespace fs = std::filesystem;

namespace {

const std::string kPinch = testutil::data("corpus/leap/pinch-57fps.json");
const std::string kCorpus = testutil::data("corpus/anyscript");
const char* const kNine[] = {"Finger1.any", "Finger2.any", "Finger3.any",    "Finger4.any",     "Finger5.any",
                             "Wrist.any",   "Elbow.any",   "TimeSeries.any", "FingerLength.any"};

// golden[frame][joint] = x, y, z (degrees)
using Golden = std::vector<std::map<std::string, std::array<double, 3>>>;
Golden read_golden() {
    std::istringstream in(read_file(testutil::data("golden/pinch-57fps.anybody-horizontal.csv")));
    std::string line;
    std::getline(in, line);
    Golden g;
    while (std::getline(in, line)) {
        int frame = 0;
        double t, x, y, z;
        char joint[64];
        REQUIRE(std::sscanf(line.c_str(), "%d,%lf,%63[^,],%lf,%lf,%lf", &frame, &t, joint, &x, &y, &z) == 6);
        if (static_cast<int>(g.size()) <= frame) g.resize(static_cast<std::size_t>(frame) + 1);
        g[static_cast<std::size_t>(frame)][joint] = {x, y, z};
    }
    return g;
}

// Independent of our reader: `AnyVector Name = {a, b, ...};` by regex and
// sscanf.
std::map<std::string, std::vector<double>> regex_vectors(const std::string& text) {
    std::map<std::string, std::vector<double>> out;
    static const std::regex re(R"(AnyVector\s+(\w+)\s*=\s*\{([^}]*)\}\s*;)");
    for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
        std::vector<double> v;
        std::string body = (*it)[2];
        std::size_t p = 0;
        while (p < body.size()) {
            std::size_t c = body.find(',', p);
            if (c == std::string::npos) c = body.size();
            double x = 0;
            if (std::sscanf(body.substr(p, c - p).c_str(), "%lf", &x) == 1) v.push_back(x);
            p = c + 1;
        }
        out[(*it)[1]] = v;
    }
    return out;
}

std::map<std::string, std::string> dir_bytes(const std::string& dir) {
    std::map<std::string, std::string> m;
    for (auto& e : fs::directory_iterator(dir))
        m[e.path().filename().string()] = e.is_regular_file() ? read_file(e.path().string()) : "<dir>";
    return m;
}

std::string copy_corpus(const std::string& name) {
    std::string dir = testutil::scratch_dir(name);
    for (auto& e : fs::directory_iterator(kCorpus)) fs::copy_file(e.path(), fs::path(dir) / e.path().filename());
    return dir;
}

std::string error_of(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("other: ") + e.what();
    }
    return "no error";
}

struct Rule {
    std::string file, vec, node;
    int axis;
    double scale, add;
};

// docs/anyscript.md 2-6, written out independently of the writer.
std::vector<Rule> rules() {
    std::vector<Rule> r = {
        {"Finger1.any", "CMCFlexionVec", "RightHandThumb2", 0, -1, 0},
        {"Finger1.any", "CMCAbductionVec", "RightHandThumb2", 1, -1, 0},
        {"Finger1.any", "MCPFlexionVec", "RightHandThumb3", 0, -1, 0},
        {"Finger1.any", "MCPAbductionVec", "RightHandThumb3", 1, -1, 0},
        {"Finger1.any", "DIPFlexionVec", "RightHandThumb4", 0, -1, 0},
        {"Finger1.any", "CMCDeviationPlotVec", "RightHandThumb2", 2, -1, 0},
        {"Finger1.any", "MCPDeviationPlotVec", "RightHandThumb3", 2, -1, 0},
        {"Finger1.any", "DIPAbductionPlotVec", "RightHandThumb4", 1, -1, 0},
        {"Finger1.any", "DIPDeviationPlotVec", "RightHandThumb4", 2, -1, 0},
        {"Wrist.any", "WristFlexionVec", "RightHand", 0, -1, 0},
        {"Wrist.any", "WristAbductionVec", "RightHand", 1, -1, 0},
        {"Wrist.any", "WristDeviationPlotVec", "RightHand", 2, -1, 0},
        {"Elbow.any", "ElbowPronationVec", "RightElbow", 2, 1, 95},
        {"Elbow.any", "ElbowFlexionPlotVec", "RightElbow", 0, 1, 0},
        {"Elbow.any", "ElbowAbductionPlotVec", "RightElbow", 1, 1, 0},
    };
    const char* const fingers[] = {"Index", "Middle", "Ring", "Pinky"};
    for (int f = 0; f < 4; ++f) {
        std::string file = "Finger" + std::to_string(f + 2) + ".any", base = std::string("RightHand") + fingers[f];
        std::string n2 = base + "2", n3 = base + "3", n4 = base + "4";
        r.push_back({file, "MCPFlexionVec", n2, 0, -1, 0});
        r.push_back({file, "MCPAbductionVec", n2, 1, -1, 0});
        r.push_back({file, "PIPFlexionVec", n3, 0, -1, 0});
        r.push_back({file, "DIPFlexionVec", n4, 0, -1, 0});
        r.push_back({file, "MCPDeviationPlotVec", n2, 2, -1, 0});
        r.push_back({file, "PIPAbductionPlotVec", n3, 1, -1, 0});
        r.push_back({file, "PIPDeviationPlotVec", n3, 2, -1, 0});
        r.push_back({file, "DIPAbductionPlotVec", n4, 1, -1, 0});
        r.push_back({file, "DIPDeviationPlotVec", n4, 2, -1, 0});
    }
    return r;
}

SolveResult solve_pinch(ReferenceMode mode, int range_first = 0) {
    Take take = read_leap_recording(kPinch);
    SolveOptions opt;
    opt.reference = mode;
    opt.range_first = range_first;
    return solve(take, opt);
}

}  // namespace

TEST_CASE("anyscript writer: pinch-57fps (anybody-horizontal) follows docs/anyscript.md 2-6 from the golden angles") {
    SolveResult r = solve_pinch(ReferenceMode::AnyBodyHorizontal);
    std::string dir = testutil::scratch_dir("anyscript-golden");
    InterpolationHeader h{kPinch, "anybody-horizontal", {"arm estimated"}};
    auto paths = write_interpolation_files(dir, angles_of(r), r.skeleton, h);
    REQUIRE(paths.size() == 9);
    for (const char* f : kNine) CHECK(fs::exists(fs::path(dir) / f));
    CHECK(testutil::list_dir(dir).size() == 9);  // no temporaries left

    Golden g = read_golden();
    REQUIRE(g.size() == 133);
    std::map<std::string, AnyScriptModel> models;
    std::map<std::string, std::map<std::string, std::vector<double>>> regexed;
    for (const char* f : kNine) {
        std::string text = read_file(dir + "/" + f);
        models[f] = parse_anyscript(text, f);
        regexed[f] = regex_vectors(text);
        // Our own header comment: the file, the tool, the source, the mode, the estimate.
        CAPTURE(f);
        CHECK(text.rfind(std::string("// ") + f + ":", 0) == 0);
        CHECK(text.find("rosemotion") != std::string::npos);
        CHECK(text.find("pinch-57fps.json") != std::string::npos);
        CHECK(text.find("anybody-horizontal") != std::string::npos);
        CHECK(text.find("// Note: arm estimated") != std::string::npos);
        CHECK(text.find("-0.00,") == std::string::npos);
        CHECK(text.find("nan") == std::string::npos);
    }
    int checked = 0;
    double worst = 0;
    for (const Rule& rule : rules()) {
        CAPTURE(rule.file);
        CAPTURE(rule.vec);
        const AnyItem* item = models[rule.file].find(rule.vec);
        REQUIRE(item != nullptr);
        REQUIRE(item->is_vector());
        CHECK(item->type == "AnyVector");
        const auto& ours = item->value.numbers;
        REQUIRE(ours.size() == 133);
        REQUIRE(regexed[rule.file].count(rule.vec) == 1);
        CHECK(regexed[rule.file][rule.vec] == ours);
        for (int f = 0; f < 133; ++f) {
            double want =
                rule.scale * g[static_cast<std::size_t>(f)].at(rule.node)[static_cast<std::size_t>(rule.axis)] +
                rule.add;
            const std::string& sp = item->value.spelling[static_cast<std::size_t>(f)];
            auto dot = sp.find('.');
            REQUIRE(dot != std::string::npos);
            CHECK(sp.size() - dot - 1 == 2);
            CHECK(sp != "-0.00");
            // Equal to the printed precision (the golden values carry 9 decimals).
            double e = std::fabs(ours[static_cast<std::size_t>(f)] - want);
            worst = std::max(worst, e);
            if (e > 0.005 + 1e-6) CHECK_MESSAGE(false, "frame " << f + 1 << ": " << sp << " vs " << want);
            ++checked;
        }
    }
    CHECK(checked == 51 * 133);
    CHECK(worst <= 0.005 + 1e-6);

    // Matrices built from the vectors, transposed.
    auto mat = [&](const std::string& file, const std::string& name, std::vector<std::string> refs) {
        const AnyItem* m = models[file].find(name);
        REQUIRE(m != nullptr);
        CHECK(m->type == "AnyMatrix");
        CHECK(m->value.kind == AnyValue::Kind::References);
        CHECK(m->value.transposed);
        CHECK(m->value.refs == refs);
        std::regex re("AnyMatrix\\s+" + name + "\\s*=\\s*\\{([^}]*)\\}'\\s*;");
        CHECK(std::regex_search(read_file(dir + "/" + file), re));
    };
    mat("Finger1.any", "CMC1", {"CMCFlexionVec", "CMCAbductionVec", "CMCDeviationPlotVec"});
    mat("Finger1.any", "MCP1", {"MCPFlexionVec", "MCPAbductionVec", "MCPDeviationPlotVec"});
    mat("Finger1.any", "DIP1", {"DIPFlexionVec", "DIPAbductionPlotVec", "DIPDeviationPlotVec"});
    for (int n = 2; n <= 5; ++n) {
        std::string f = "Finger" + std::to_string(n) + ".any", k = std::to_string(n);
        mat(f, "MCP" + k, {"MCPFlexionVec", "MCPAbductionVec", "MCPDeviationPlotVec"});
        mat(f, "PIP" + k, {"PIPFlexionVec", "PIPAbductionPlotVec", "PIPDeviationPlotVec"});
        mat(f, "DIP" + k, {"DIPFlexionVec", "DIPAbductionPlotVec", "DIPDeviationPlotVec"});
    }

    // TimeSerie: 133 values i/132 with 5 decimals.
    const AnyItem* ts = models["TimeSeries.any"].find("TimeSerie");
    REQUIRE(ts != nullptr);
    REQUIRE(ts->value.spelling.size() == 133);
    for (int i = 0; i < 133; ++i) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.5f", i / 132.0);
        CHECK(ts->value.spelling[static_cast<std::size_t>(i)] == buf);
    }
    CHECK(ts->value.spelling.front() == "0.00000");
    CHECK(ts->value.spelling.back() == "1.00000");

    // FingerLength: metres from the skeleton's rest offsets, full precision.
    std::string fl = read_file(dir + "/FingerLength.any");
    std::map<std::string, double> len;
    static const std::regex dv(R"((\w+)\s*=\s*DesignVar\(([^)]*)\)\s*;)");
    for (auto it = std::sregex_iterator(fl.begin(), fl.end(), dv); it != std::sregex_iterator(); ++it)
        len[(*it)[1]] = std::strtod(std::string((*it)[2]).c_str(), nullptr);
    CHECK(len.size() == 22);
    auto off = [&](const std::string& node) {
        return r.skeleton.joints[static_cast<std::size_t>(r.skeleton.find("Right" + node))].offset;
    };
    CHECK(len["LowerArmLength"] == norm(off("Hand")) / 1000);
    double hl = norm(off("HandMiddle1") + off("HandMiddle2") + off("HandMiddle3") + off("HandMiddle4") +
                     off("HandMiddle4_Nub")) /
                1000;
    CHECK(len["HandLength"] == hl);
    CHECK(len["HandBreadth"] == hl * 0.098 / 0.2);
    CHECK(len["ThumbMCLength"] == norm(off("HandThumb3")) / 1000);
    CHECK(len["ThumbPPLength"] == norm(off("HandThumb4")) / 1000);
    CHECK(len["ThumbDPLength"] == norm(off("HandThumb4_Nub")) / 1000);
    const char* fingers[] = {"Index", "Middle", "Ring", "Pinky"};
    for (int f = 0; f < 4; ++f) {
        std::string p = "Finger" + std::to_string(f + 2), n = std::string("Hand") + fingers[f];
        CHECK(len[p + "MCLength"] == norm(off(n + "2")) / 1000);
        CHECK(len[p + "PPLength"] == norm(off(n + "3")) / 1000);
        CHECK(len[p + "MPLength"] == norm(off(n + "4")) / 1000);
        CHECK(len[p + "DPLength"] == norm(off(n + "4_Nub")) / 1000);
    }
    for (auto& [k, v] : len) CHECK_MESSAGE(v > 0.005, k);  // plausible human lengths
    CHECK(models["FingerLength.any"].find("HandLength")->value.kind == AnyValue::Kind::DesignVar);
    static const std::regex plain(R"(= DesignVar\(0\.[0-9]+\);\n)");  // fixed notation, no exponent
    CHECK(std::distance(std::sregex_iterator(fl.begin(), fl.end(), plain), std::sregex_iterator()) == 22);
}

TEST_CASE("anyscript writer: number formats, time series decimals, left hands, refusals") {
    CHECK(format_angle_2(-0.004) == "0.00");
    CHECK(format_angle_2(-0.0) == "0.00");
    CHECK(format_angle_2(-0.006) == "-0.01");
    CHECK(format_angle_2(1.005) == "1.00");  // 1.00499999999999989...
    CHECK(format_angle_2(95 + 12.345678) == "107.35");
    CHECK(format_angle_2(-1234.5) == "-1234.50");
    CHECK(format_time_serie(2) == std::vector<std::string>{"0.00000", "1.00000"});
    CHECK(format_time_serie(3) == std::vector<std::string>{"0.00000", "0.50000", "1.00000"});
    CHECK_THROWS_AS(format_time_serie(1), std::invalid_argument);
    int d = 0;
    CHECK(format_time_serie(100001, &d).size() == 100001);
    CHECK(d == 5);  // steps of exactly 1e-5 still print distinct
    for (int n : {150000, 1000002}) {
        auto t = format_time_serie(n, &d);
        CAPTURE(n);
        CHECK(d == (n == 150000 ? 6 : 7));
        CHECK(t.front() == "0." + std::string(static_cast<std::size_t>(d), '0'));
        CHECK(t.back() == "1." + std::string(static_cast<std::size_t>(d), '0'));
        bool increasing = true;
        for (std::size_t i = 1; i < t.size(); ++i) increasing = increasing && std::stod(t[i]) > std::stod(t[i - 1]);
        CHECK(increasing);
    }

    // A left hand: Left... names, same variables.
    SolveResult r = solve_pinch(ReferenceMode::FirstFrame);
    JointAngles a = angles_of(r);
    Skeleton sk = r.skeleton;
    for (auto& n : a.joints)
        if (n.rfind("Right", 0) == 0) n = "Left" + n.substr(5);
    for (auto& j : sk.joints)
        if (j.name.rfind("Right", 0) == 0) j.name = "Left" + j.name.substr(5);
    auto left = format_interpolation_files(a, sk, {"x", "first-frame", {}});
    auto right = format_interpolation_files(angles_of(r), r.skeleton, {"x", "first-frame", {}});
    REQUIRE(left.size() == 9);
    for (std::size_t i = 0; i < 9; ++i) {
        CHECK(left[i].name == kNine[i]);
        AnyScriptModel lm = parse_anyscript(left[i].text, left[i].name),
                       rm = parse_anyscript(right[i].text, right[i].name);
        auto lv = lm.vectors(), rv = rm.vectors();
        REQUIRE(lv.size() == rv.size());
        for (std::size_t k = 0; k < lv.size(); ++k) CHECK(lv[k]->value.spelling == rv[k]->value.spelling);
    }
    CHECK(left[1].text.find("left hand") != std::string::npos);
    CHECK(left[1].text.find("LeftHandIndex2") != std::string::npos);

    // Refusals.
    JointAngles one = a;
    one.times_s.resize(1);
    one.deg.resize(a.joints.size() * 3);
    CHECK_THROWS_AS(format_interpolation_files(one, sk, {}), std::invalid_argument);
    JointAngles bad = angles_of(r);
    bad.deg[3 * 5] = std::nan("");
    CHECK_THROWS_WITH_AS(format_interpolation_files(bad, r.skeleton, {}), doctest::Contains("non-finite"),
                         std::invalid_argument);
    Skeleton nohand;
    CHECK_THROWS_AS(format_interpolation_files(angles_of(r), nohand, {}), std::invalid_argument);
}

TEST_CASE("anyscript reader: every corpus file parses into its vectors") {
    const std::map<std::string, std::vector<std::string>> expect = {
        {"Elbow.any", {"ElbowPronationVec"}},
        {"Finger1.any", {"CMCAbductionVec", "CMCFlexionVec", "MCPFlexionVec", "MCPAbductionVec", "DIPFlexionVec"}},
        {"Finger2.any", {"MCPFlexionVec", "MCPAbductionVec", "PIPFlexionVec", "DIPFlexionVec"}},
        {"Finger3.any", {"MCPFlexionVec", "MCPAbductionVec", "PIPFlexionVec", "DIPFlexionVec"}},
        {"Finger4.any", {"MCPFlexionVec", "MCPAbductionVec", "PIPFlexionVec", "DIPFlexionVec"}},
        {"Finger5.any", {"MCPFlexionVec", "MCPAbductionVec", "PIPFlexionVec", "DIPFlexionVec"}},
        {"TimeSeries.any", {"TimeSerie"}},
        {"Wrist.any", {"WristFlexionVec", "WristAbductionVec"}},
    };
    auto files = testutil::list_dir(kCorpus, ".any");
    REQUIRE(files.size() == expect.size());
    std::size_t frames = read_anyscript(kCorpus + "/TimeSeries.any").find("TimeSerie")->value.numbers.size();
    CHECK(frames == 203);
    for (auto& path : files) {
        std::string name = fs::path(path).filename().string();
        CAPTURE(name);
        std::string text = read_file(path);
        AnyScriptModel m = parse_anyscript(text, path);
        CHECK(format_anyscript(m) == text);  // every byte kept
        REQUIRE(!m.items.empty());
        CHECK(m.items[0].kind == AnyItem::Kind::Comment);
        CHECK(m.items[0].text.rfind("//", 0) == 0);
        std::vector<std::string> names;
        for (auto* v : m.vectors()) {
            names.push_back(v->name);
            CHECK(v->type == "AnyVector");
            CHECK(v->value.numbers.size() == frames);
        }
        CHECK(names == expect.at(name));
        auto rx = regex_vectors(text);
        CHECK(rx.size() == names.size());
        for (auto* v : m.vectors()) CHECK(rx[v->name] == v->value.numbers);
    }
    auto ts = read_anyscript(kCorpus + "/TimeSeries.any").find("TimeSerie")->value;
    CHECK(ts.spelling.front() == "0.0000");
    CHECK(ts.numbers.back() == 1.0);
    auto wr = read_anyscript(kCorpus + "/Wrist.any").find("WristAbductionVec")->value.spelling;
    CHECK(std::find(wr.begin(), wr.end(), "-0.00") != wr.end());  // the original wrote "-0.00"; we read it
}

TEST_CASE("anyscript reader: statements, comments, line breaks, DesignVar, folders") {
    const std::string text =
        "/* block\n   comment */\n#include \"x.any\"\n// line comment\n"
        "AnyVector A = {1, -2.5, +3, .5, 1e-4, 0.0050};  // trailing\n"
        "AnyVector B\n  =\n  {\n   4,\n   // inner\n   5, /* mid */ 6\n  }\n;\n"
        "AnyMatrix M = {A, B, Main.C}';\n"
        "AnyMatrix R = {{1, 2}, {3, 4}};\n"
        "AnyVar x = 1.5;\nAnyVar y ?\?= DesignVar(-0.25);\n"
        "HandLength = DesignVar(0.2);\nMain.Study.nStep = 150;\n"
        "AnyFolder F = { AnyVar a = 1; AnyVector v = {1,2}*pi/180; };\n"
        "AnyVector E = {1, 2}*pi/180;\nAnyVector Empty = {};\n";
    AnyScriptModel m = parse_anyscript(text, "t.any");
    CHECK(format_anyscript(m) == text);
    using K = AnyItem::Kind;
    using V = AnyValue::Kind;
    std::vector<K> kinds;
    for (auto& i : m.items) kinds.push_back(i.kind);
    CHECK(kinds == std::vector<K>{K::Comment, K::Preprocessor, K::Comment, K::Statement, K::Comment, K::Statement,
                                  K::Statement, K::Statement, K::Statement, K::Statement, K::Statement, K::Statement,
                                  K::Statement, K::Statement, K::Statement});
    CHECK(m.items[0].text == "/* block\n   comment */");
    CHECK(m.items[1].text == "#include \"x.any\"");
    CHECK(m.items[4].text == "// trailing");
    CHECK(m.items[4].leading == "  ");
    const AnyItem* a = m.find("A");
    CHECK(a->line == 5);
    CHECK(a->column == 1);
    CHECK(a->value.numbers == std::vector<double>{1, -2.5, 3, 0.5, 1e-4, 0.005});
    CHECK(a->value.spelling == std::vector<std::string>{"1", "-2.5", "3", ".5", "1e-4", "0.0050"});
    const AnyItem* b = m.find("B");
    CHECK(b->value.numbers == std::vector<double>{4, 5, 6});
    CHECK(b->inner_comments == std::vector<std::string>{"// inner", "/* mid */"});
    const AnyItem* mm = m.find("M");
    CHECK(mm->value.kind == V::References);
    CHECK(mm->value.refs == std::vector<std::string>{"A", "B", "Main.C"});
    CHECK(mm->value.transposed);
    CHECK(m.find("R")->value.rows == std::vector<std::vector<double>>{{1, 2}, {3, 4}});
    CHECK(m.find("x")->value.kind == V::Number);
    CHECK(m.find("x")->value.numbers[0] == 1.5);
    CHECK(m.find("y")->op == "?\?=");
    CHECK(m.find("y")->value.kind == V::DesignVar);
    CHECK(m.find("y")->value.numbers[0] == -0.25);
    CHECK(m.find("HandLength")->type.empty());
    CHECK(m.find("HandLength")->value.numbers[0] == 0.2);
    CHECK(m.find("Main.Study.nStep")->value.numbers[0] == 150);
    CHECK(m.find("F")->value.kind == V::Raw);
    CHECK(m.find("F")->value.raw == "{ AnyVar a = 1; AnyVector v = {1,2}*pi/180; }");
    CHECK(m.find("E")->value.kind == V::Raw);
    CHECK(m.find("Empty")->is_vector());
    CHECK(m.find("Empty")->value.numbers.empty());

    // Regenerating a statement keeps its inner comments and everything else.
    m.find("B")->set_vector({"7", "8"});
    std::string out = format_anyscript(m);
    CHECK(out.find("// inner\n/* mid */\nAnyVector B = {\n  7, 8\n};\nAnyMatrix M") != std::string::npos);
    AnyScriptModel back = parse_anyscript(out, "t2.any");
    CHECK(back.items.size() == m.items.size() + 2);  // the two comments are items now
    CHECK(back.find("B")->value.numbers == std::vector<double>{7, 8});
    CHECK(format_anyscript(back) == out);

    // CRLF, BOM and no final newline survive; a regenerated statement uses CRLF.
    std::string crlf = "\xEF\xBB\xBF// c\r\nAnyVector T = {0,\r\n 1};\r\nAnyVar z = 2;";
    AnyScriptModel c = parse_anyscript(crlf, "c.any");
    CHECK(format_anyscript(c) == crlf);
    CHECK(c.find("T")->value.numbers == std::vector<double>{0, 1});
    CHECK(c.items[0].text == "// c");
    c.find("T")->set_vector({"0", "0.5", "1"});
    CHECK(format_anyscript(c) == "\xEF\xBB\xBF// c\r\nAnyVector T = {\r\n  0, 0.5, 1\r\n};\r\nAnyVar z = 2;");
}

TEST_CASE("anyscript reader: malformed input gives file:line:column: expected ...") {
    struct Case {
        std::string text, error;
    };
    const std::vector<Case> cases = {
        {"AnyVector A = {1, 2, 3;\n", "m.any:1:23: expected '}' to close the '{' at line 1, column 15, found ';'"},
        {"// ok\n/* open", "m.any:2:1: expected '*/' to close this comment before the end of the file"},
        {"AnyVector A = {1, 2}\nAnyVector B = {3};",
         "m.any:1:21: expected ';' after the value of A, found 'AnyVector'"},
        {"AnyVector A {1};", "m.any:1:13: expected '=' after AnyVector A, found '{'"},
        {"AnyVector = {1};", "m.any:1:11: expected a name after AnyVector, found '='"},
        {"AnyVector A = {1,, 2};", "m.any:1:18: expected a value before ','"},
        {"AnyVector A = {1 2};", "m.any:1:18: expected ',' or '}' before the number 2"},
        {"AnyMatrix R = {{1, 2},\n {3}};", "m.any:2:2: expected 2 values in this row (as in the first row), found 1"},
        {"AnyVector A = {1, 2 @};", "m.any:1:21: expected a name, a number or an operator, found '@'"},
        {"x = \"abc;\n", "m.any:1:5: expected '\"' to close this string on its line"},
        {"AnyVector A = {1, 2};\n}", "m.any:2:1: expected a statement, found '}'"},
        {"AnyVector A = {1, 2);", "m.any:1:20: expected '}' to close the '{' at line 1, column 15, found ')'"},
        {"AnyVar x = 1e999;", "m.any:1:12: expected a finite number, found 1e999"},
        {"AnyVector A = {1, 2}", "m.any:1:21: expected ';' after this statement, found the end of the file"},
        {"AnyFolder F = {\n  AnyVar a = 1;\n", "m.any:1:15: expected '}' to close this '{' before the end of the file"},
        {"HandLength = DesignVar(0.2)\nHandBreadth = DesignVar(0.1);",
         "m.any:1:28: expected ';' after the value of HandLength, found 'HandBreadth'"},
        {"AnyVar x = ;", "m.any:1:11: expected a value after '='"},
        {";", "m.any:1:1: expected a statement before ';'"},
    };
    for (auto& c : cases) {
        CAPTURE(c.text);
        CHECK(error_of([&] { parse_anyscript(c.text, "m.any"); }) == c.error);
    }
}

TEST_CASE("anyscript reader: truncated and mutated corpus text never crashes, accepted text round-trips") {
    const std::string chars = "{};,='/*-+.e#\"@\n 0x";
    unsigned seed = 12345;
    auto rnd = [&] { return seed = seed * 1103515245u + 12345u, (seed >> 8) & 0xffffff; };
    int accepted = 0, rejected = 0;
    auto probe = [&](const std::string& t) {
        try {
            AnyScriptModel m = parse_anyscript(t, "fuzz.any");
            CHECK(format_anyscript(m) == t);
            ++accepted;
        } catch (const InputError& e) {
            CHECK(std::string(e.what()).rfind("fuzz.any:", 0) == 0);
            ++rejected;
        }
    };
    for (auto& path : testutil::list_dir(kCorpus, ".any")) {
        std::string text = read_file(path);
        for (std::size_t cut = 0; cut < text.size(); cut += 41) probe(text.substr(0, cut));
        for (int k = 0; k < 150; ++k) {
            std::string t = text;
            for (int m = 0; m < 3; ++m) t[rnd() % t.size()] = chars[rnd() % chars.size()];
            probe(t);
        }
    }
    CHECK(accepted > 0);
    CHECK(rejected > 0);
}

TEST_CASE("anyscript cut: the corpus folder cut to a range, everything else unchanged") {
    for (auto [first, last] : std::vector<std::pair<int, int>>{{11, 60}, {0, 100}, {150, 0}, {1, 203}}) {
        CAPTURE(first);
        CAPTURE(last);
        std::string dir = copy_corpus("anyscript-cut");
        CutResult res = cut_interpolation_dir(dir, first, last);
        const int a = first ? first : 1, b = last ? last : 203, kept = b - a + 1;
        CHECK(res.frames_before == 203);
        CHECK(res.frames_after == kept);
        CHECK(res.files.size() == 8);
        CHECK(testutil::list_dir(dir).size() == 8);  // no temporaries or backups left
        const auto times = format_time_serie(kept);
        for (auto& path : testutil::list_dir(kCorpus, ".any")) {
            std::string name = fs::path(path).filename().string();
            CAPTURE(name);
            AnyScriptModel before = read_anyscript(path);
            AnyScriptModel after = read_anyscript(dir + "/" + name);
            REQUIRE(after.items.size() == before.items.size());
            CHECK(after.trailing == before.trailing);
            for (std::size_t i = 0; i < before.items.size(); ++i) {
                const AnyItem &x = before.items[i], &y = after.items[i];
                CHECK(y.kind == x.kind);
                CHECK(y.leading == x.leading);
                if (!x.is_vector()) {
                    CHECK(y.text == x.text);
                    continue;
                }
                REQUIRE(y.is_vector());
                CHECK(y.type == x.type);
                CHECK(y.name == x.name);
                if (x.name == "TimeSerie") {
                    CHECK(y.value.spelling == times);
                } else {
                    std::vector<std::string> want(x.value.spelling.begin() + (a - 1), x.value.spelling.begin() + b);
                    CHECK(y.value.spelling == want);  // kept values keep their spelling
                }
            }
            CHECK(regex_vectors(read_file(dir + "/" + name)).size() == before.vectors().size());
        }
    }
    // A folder written by our writer (with FingerLength.any) cuts too; FingerLength is left alone.
    SolveResult r = solve_pinch(ReferenceMode::AnyBodyHorizontal);
    std::string dir = testutil::scratch_dir("anyscript-cut-ours");
    write_interpolation_files(dir, angles_of(r), r.skeleton, {"p", "anybody-horizontal", {}});
    std::string fl = read_file(dir + "/FingerLength.any");
    CutResult res = cut_interpolation_dir(dir, 3, 42);
    CHECK(res.files.size() == 8);
    CHECK(read_file(dir + "/FingerLength.any") == fl);
    auto f2 = read_anyscript(dir + "/Finger2.any");
    for (auto* v : f2.vectors()) CHECK(v->value.numbers.size() == 40);
    CHECK(f2.find("MCP2")->value.refs.size() == 3);
}

TEST_CASE("anyscript cut: failures are clear and leave the files byte-identical") {
    std::string dir = copy_corpus("anyscript-cut-fail");
    auto before = dir_bytes(dir);
    auto expect_error = [&](const std::string& d, int a, int b, const std::string& needle) {
        std::string e = error_of([&] { cut_interpolation_dir(d, a, b); });
        CAPTURE(e);
        CHECK(e.find(needle) != std::string::npos);
    };
    expect_error(dir, 150, 300, "range 150:300 is outside the data: the files hold 203 frames (1..203)");
    expect_error(dir, 204, 0, "outside the data");
    expect_error(dir, 7, 7, "at least 2");
    CHECK(dir_bytes(dir) == before);

    // Vectors of different lengths: named, with the location.
    std::string f2 = read_file(dir + "/Finger2.any");
    write_file_atomic(dir + "/Finger2.any", f2.substr(0, f2.find("-11.53,")) + f2.substr(f2.find("-11.53,") + 7));
    before = dir_bytes(dir);
    expect_error(dir, 1, 10, "Finger2.any:2:1: AnyVector MCPFlexionVec has 202 values but TimeSerie (");
    CHECK(dir_bytes(dir) == before);
    // A parse error anywhere stops the cut before anything is written.
    write_file_atomic(dir + "/Finger2.any", f2);
    write_file_atomic(dir + "/Wrist.any", "AnyVector WristFlexionVec = {1, 2,\n");
    before = dir_bytes(dir);
    expect_error(dir, 1, 10, "Wrist.any:1:29: expected '}'");
    CHECK(dir_bytes(dir) == before);
    write_file_atomic(dir + "/Wrist.any", "AnyVector WristFlexionVec = {1, 2}*pi/180;\n");
    expect_error(dir, 1, 10, "Wrist.any:1:1: AnyVector WristFlexionVec is not a list of numbers");

    std::string empty = testutil::scratch_dir("anyscript-cut-empty");
    expect_error(empty, 1, 2, "no interpolation files");
    write_file_atomic(empty + "/FingerLength.any", "HandLength = DesignVar(0.2);\n");
    expect_error(empty, 1, 2, "no interpolation files");
    write_file_atomic(empty + "/Finger2.any", "AnyVector MCPFlexionVec = {1, 2, 3};\n");
    expect_error(empty, 1, 2, "no TimeSerie vector");
    expect_error(empty + "/missing", 1, 2, "expected a folder");

    // A rename that fails half-way is undone: every file as before, no leftovers.
    std::string d3 = copy_corpus("anyscript-cut-rollback");
    fs::remove(d3 + "/Wrist.any");
    fs::create_directory(d3 + "/Wrist.any");  // not a file: skipped by the cut, but blocks writes
    auto snap = dir_bytes(d3);
    std::vector<NamedText> files = {{"Elbow.any", "new elbow\n"},
                                    {"Finger1.any", "new\n"},
                                    {"Brand.any", "x\n"},
                                    {"Wrist.any", "cannot\n"},
                                    {"TimeSeries.any", "late\n"}};
    CHECK_THROWS_WITH_AS(write_files_together(d3, files), doctest::Contains("no file in"), std::runtime_error);
    CHECK(dir_bytes(d3) == snap);
    CHECK_THROWS_AS(write_files_together(d3 + "/nope", {{"a.any", "x"}}), std::runtime_error);
    CHECK(dir_bytes(d3) == snap);
}

TEST_CASE("anyscript: hand_rest_skeleton of rotation- and position-mode BVH") {
    SolveResult r = solve_pinch(ReferenceMode::AnyBodyHorizontal);
    Motion rot = to_motion(r, BvhChannels::Rotation);
    Skeleton a = hand_rest_skeleton(rot, "rot.bvh");
    REQUIRE(a.joints.size() == 27);
    for (int n = 0; n < 27; ++n) {
        CHECK(a.joints[static_cast<std::size_t>(n)].name == r.skeleton.joints[static_cast<std::size_t>(n)].name);
        CHECK(norm(a.joints[static_cast<std::size_t>(n)].offset -
                   r.skeleton.joints[static_cast<std::size_t>(n)].offset) < 1e-12);
    }
    // Position mode: OFFSET 0, the bone lengths come from the first frame's channels.
    std::string text = format_bvh(to_motion(r, BvhChannels::Position));
    Motion pos = parse_bvh(text, "pos.bvh").motion;
    CHECK(pos.skeleton.joints[static_cast<std::size_t>(pos.skeleton.find("RightHandIndex3"))].offset.x == 0);
    Skeleton b = hand_rest_skeleton(pos, "pos.bvh");
    for (int n = 2; n < 27; ++n) {
        CAPTURE(b.joints[static_cast<std::size_t>(n)].name);
        CHECK(std::fabs(norm(b.joints[static_cast<std::size_t>(n)].offset) -
                        norm(r.skeleton.joints[static_cast<std::size_t>(n)].offset)) < 1e-5);
    }
    // Not the hand skeleton: clear messages.
    auto cmu = read_bvh(testutil::data("corpus/bvh/cmu_01_01_mb.bvh")).motion;
    CHECK(error_of([&] { hand_rest_skeleton(cmu, "cmu.bvh"); }).find("cmu.bvh: not the 27-node hand skeleton") == 0);
    Motion cut = rot;
    cut.skeleton.joints[static_cast<std::size_t>(cut.skeleton.find("RightHandRing4_Nub"))].name = "Tip";
    CHECK(error_of([&] { hand_rest_skeleton(cut, "x.bvh"); }).find("no joint named RightHandRing4_Nub") !=
          std::string::npos);
}

TEST_CASE("cli: convert --to anybody writes the nine files from a recording or a hand BVH") {
    std::string dir = testutil::scratch_dir("cli-anybody");
    const std::string lz = testutil::data("corpus/leap/pinch-57fps.json.lz");
    auto r = run({testutil::exe(), "convert", lz, dir + "/h", "--to", "anybody"});
    REQUIRE(r.exit_code == 0);
    CHECK(testutil::list_dir(dir + "/h").size() == 9);
    for (const char* f : kNine) {
        CAPTURE(f);
        std::string text = read_file(dir + "/h/" + std::string(f));
        CHECK(text.find("// Reference: anybody-horizontal;") != std::string::npos);  // the default here
        parse_anyscript(text, f);
    }
    // Same values as the engine gives for the .json: by default the wrist and
    // elbow of a recording without arm data are not measured (neutral
    // posture); --arm-estimate identity gives the original program's estimate.
    r = run({testutil::exe(), "convert", lz, dir + "/hi", "--to", "anybody", "--arm-estimate", "identity"});
    REQUIRE(r.exit_code == 0);
    SolveResult s = solve_pinch(ReferenceMode::AnyBodyHorizontal);
    for (ArmEstimate arm : {ArmEstimate::NotMeasured, ArmEstimate::Identity}) {
        const std::string out = dir + (arm == ArmEstimate::Identity ? "/hi/" : "/h/");
        auto engine = format_interpolation_files(angles_of(s, arm), s.skeleton, {"x", "y", {}});
        for (auto& f : engine) {
            auto ours = read_anyscript(out + f.name), want = parse_anyscript(f.text, f.name);
            for (auto* v : want.vectors()) CHECK(ours.find(v->name)->value.spelling == v->value.spelling);
        }
    }
    const AnyScriptModel wrist = read_anyscript(dir + "/h/Wrist.any"), elbow = read_anyscript(dir + "/h/Elbow.any");
    CHECK(wrist.find("WristFlexionVec")->value.numbers.size() == 133);
    for (double v : wrist.find("WristFlexionVec")->value.numbers) CHECK(v == 0.0);
    for (double v : elbow.find("ElbowPronationVec")->value.numbers) CHECK(v == 95.0);
    CHECK(read_file(dir + "/h/Wrist.any").find("not measured") != std::string::npos);
    r = run({testutil::exe(), "convert", kPinch, dir + "/ff", "--to", "anybody", "--reference", "first-frame",
             "--range", "5:24"});
    REQUIRE(r.exit_code == 0);
    CHECK(read_file(dir + "/ff/Wrist.any").find("// Reference: first-frame;") != std::string::npos);
    CHECK(read_anyscript(dir + "/ff/Finger3.any").find("PIPFlexionVec")->value.numbers.size() == 20);
    // The plain convert default stays first-frame.
    r = run({testutil::exe(), "convert", kPinch, dir + "/a.bvh"});
    REQUIRE(r.exit_code == 0);
    r = run({testutil::exe(), "convert", kPinch, dir + "/p.bvh", "--channels", "position", "--reference",
             "anybody-horizontal"});
    REQUIRE(r.exit_code == 0);
    for (const char* b : {"a.bvh", "p.bvh"}) {
        CAPTURE(b);
        std::string out = dir + "/from-" + b;
        r = run({testutil::exe(), "convert", dir + "/" + b, out, "--to", "anybody", "--range", "2:"});
        CAPTURE(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(testutil::list_dir(out).size() == 9);
        CHECK(read_file(out + "/Elbow.any").find("as stored in the BVH") != std::string::npos);
        CHECK(read_anyscript(out + "/TimeSeries.any").find("TimeSerie")->value.numbers.size() == 132);
        // Lengths: the rest offsets of a rotation BVH, the channel lengths of a position BVH.
        auto len = read_anyscript(out + "/FingerLength.any");
        auto off = s.skeleton.joints[static_cast<std::size_t>(s.skeleton.find("RightHandIndex3"))].offset;
        // rotation BVH: its OFFSETs (frame 1); position BVH: the first kept frame (2).
        SolveResult ff = solve_pinch(ReferenceMode::FirstFrame, std::string(b) == "a.bvh" ? 0 : 2);
        double want =
            norm(ff.skeleton.joints[static_cast<std::size_t>(ff.skeleton.find("RightHandIndex3"))].offset) / 1000;
        CHECK(std::fabs(norm(off) / 1000 - want) < 1e-3);  // same bone, any mode
        CHECK(len.find("Finger2PPLength")->value.numbers[0] == doctest::Approx(want).epsilon(1e-6));
    }
    // A BVH angle table equals the recording's (2 decimals) in the same mode.
    r = run({testutil::exe(), "convert", kPinch, dir + "/ah.bvh", "--reference", "anybody-horizontal"});
    REQUIRE(r.exit_code == 0);
    r = run({testutil::exe(), "convert", dir + "/ah.bvh", dir + "/from-ah", "--to", "anybody"});
    REQUIRE(r.exit_code == 0);
    auto x = read_anyscript(dir + "/from-ah/Finger4.any"), y = read_anyscript(dir + "/h/Finger4.any");
    for (auto* v : y.vectors())
        for (std::size_t i = 0; i < v->value.numbers.size(); ++i)
            CHECK(std::fabs(x.find(v->name)->value.numbers[i] - v->value.numbers[i]) <= 0.0100001);
}

TEST_CASE("cli: anybody cut, and bad input exits 2 with located messages") {
    std::string dir = copy_corpus("cli-anybody-cut");
    auto r = run({testutil::exe(), "anybody", "cut", dir, "--range", "2:101"});
    CAPTURE(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("kept frames 2..101 of 203") != std::string::npos);
    for (auto& p : testutil::list_dir(dir, ".any")) {
        AnyScriptModel m = read_anyscript(p);
        for (auto* v : m.vectors()) CHECK(v->value.numbers.size() == 100);
    }

    for (std::string sub : {"anybody", "anybody cut"}) {
        std::vector<std::string> argv{testutil::exe()};
        std::istringstream in(sub);
        for (std::string w; in >> w;) argv.push_back(w);
        argv.push_back("--help");
        CHECK(run(argv).exit_code == 0);
    }
    std::string bad_dir = testutil::scratch_dir("cli-anybody-bad");
    write_file_atomic(bad_dir + "/TimeSeries.any", "//TimeSeries\nAnyVector TimeSerie={0, 0.5,\n 1}\n");
    write_file_atomic(bad_dir + "/Bad.any", "// broken\nAnyVector X = {1, 2, 3};\nAnyMatrix M = {X, X}'\n");
    write_file_atomic(bad_dir + "/file.txt", "not a folder");
    auto snap = dir_bytes(bad_dir);
    struct Case {
        std::vector<std::string> args;
        std::string needle;
    };
    std::vector<Case> cases = {
        {{"anybody", "cut", dir, "--range", "50:300"}, "outside the data: the files hold 100 frames"},
        {{"anybody", "cut", dir, "--range", "9:3"}, "--range 9:3"},
        {{"anybody", "cut", dir}, "--range"},
        {{"anybody"}, "subcommand"},
        {{"anybody", "cut", bad_dir, "--range", "1:2"}, "Bad.any:3:22: expected ';' after this statement"},
        {{"anybody", "cut", bad_dir + "/file.txt", "--range", "1:2"}, "file.txt: expected a folder"},
        {{"convert", kPinch, bad_dir + "/file.txt", "--to", "anybody"}, "is not a folder"},
        {{"convert", kPinch, bad_dir + "/out", "--to", "anybody", "--range", "5:5"}, "at least 2 frames"},
        {{"convert", kPinch, bad_dir + "/out", "--to", "anybody", "--range", "500:600"}, "range"},
        {{"convert", testutil::data("corpus/bvh/cmu_01_01_mb.bvh"), bad_dir + "/out", "--to", "anybody"},
         "cannot be mapped onto the 27-node hand skeleton"},
        {{"convert", kPinch, bad_dir + "/out", "--to", "anyscript"}, "--to"},
    };
    for (auto& c : cases) {
        std::vector<std::string> argv{testutil::exe()};
        argv.insert(argv.end(), c.args.begin(), c.args.end());
        auto rr = run(argv);
        CAPTURE(c.args.back());
        CAPTURE(rr.err);
        CHECK(rr.exit_code == 2);
        CHECK(rr.err.find(c.needle) != std::string::npos);
    }
    CHECK(dir_bytes(bad_dir) == snap);  // nothing written, no output folder created
}
