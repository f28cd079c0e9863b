// A stand-in for AnyBodyCon, built by the tests: it takes the same command
// line (-m MACRO /deb 0 /ni), runs the macro's commands as far as a console
// without AnyBody can, and prints a log in AnyBodyCon's format, so that
// `rosemotion anybody run` is exercised end to end.
//
// What it really does:
// - records its argument vector, working folder, pid and the macro it was
//   given to $FAKE_ANYBODYCON_RECORD (when set);
// - `load "MAIN"`: reads MAIN (relative to the working folder), finds its
//   nStep and the interpolation files in Model/InterpolVec/ next to it;
//   a missing file gives AnyBody's "Model loading skipped" error;
// - `classoperation X.nStep "Dump"` prints the nStep it read from MAIN;
//   `... .Output.JointAngleOutputs "Dump"` prints a folder whose members are
//   the vectors of Finger2.any (wrapped over lines as AnyBodyCon does);
//   `... "Save data" --file="F"` copies $FAKE_ANYBODYCON_H5 to F;
// - $FAKE_ANYBODYCON_SLEEP=S sleeps S seconds in the first operation (for
//   the time-out test), $FAKE_ANYBODYCON_ERROR=1 prints an ERROR line in
//   the inverse dynamics, $FAKE_ANYBODYCON_EXIT=N exits with N,
//   $FAKE_ANYBODYCON_CRASH=1 aborts (SIGABRT) in the first operation, after
//   printing its start (AnyBodyCon crashing mid-run).
#include "formats/anyscript/anyscript_cut.hpp"
#include "formats/anyscript/anyscript_reader.hpp"
#include "formats/anyscript/anyscript_writer.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// The first "..." argument of a macro line (with \" escapes), after `key`.
bool quoted_after(const std::string& line, const std::string& key, std::string& out) {
    auto k = line.find(key);
    if (k == std::string::npos) return false;
    auto q = line.find('"', k + key.size());
    if (q == std::string::npos) return false;
    out.clear();
    for (std::size_t i = q + 1; i < line.size(); ++i) {
        if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '"') {
            out += '"';
            ++i;
        } else if (line[i] == '"') {
            return true;
        } else {
            out += line[i];
        }
    }
    return false;
}

void say(const std::string& s) {
    std::fputs(s.c_str(), stdout);
    std::fputc('\n', stdout);
    std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
    std::string macro_arg;
    bool ni = false;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if ((a == "-m" || a == "/m") && i + 1 < argc)
            macro_arg = argv[++i];
        else if (a == "/ni" || a == "-ni")
            ni = true;
        else if ((a == "/deb" || a == "-deb") && i + 1 < argc)
            ++i;
    }
    say("AnyBody Console Application");
    say("AnyBodyCon.exe version : 8. 2. 0. 13700 (64-bit version) [rosemotion test stand-in]");
    say("Build : 20374.39060");
    say("Copyright (c) 1999 - 2025 AnyBody Technology A/S");
    say("");
    say("Current path: " + fs::current_path().string());
    if (macro_arg.empty() || !ni) {
        say("ERROR : stand-in AnyBodyCon: expected -m MACRO and /ni");
        return 2;
    }
    std::string macro = slurp(macro_arg);
    if (const char* rec = std::getenv("FAKE_ANYBODYCON_RECORD")) {
        std::ofstream r(rec, std::ios::binary);
        r << "pid: " << getpid() << "\n";
        r << "cwd: " << fs::current_path().string() << "\n";
        for (int i = 0; i < argc; ++i) r << "argv: " << argv[i] << "\n";
        r << "macro:\n" << macro;
    }
    if (!fs::exists(macro_arg)) {
        say("ERROR : Macro file not found : " + macro_arg);
        return 1;
    }
    const char* sleep_s = std::getenv("FAKE_ANYBODYCON_SLEEP");
    bool slept = false;
    bool error = std::getenv("FAKE_ANYBODYCON_ERROR") != nullptr;
    int exit_code = std::getenv("FAKE_ANYBODYCON_EXIT") ? std::atoi(std::getenv("FAKE_ANYBODYCON_EXIT")) : 0;

    bool loaded = false;
    fs::path main_file;
    long nstep = -1;
    rosemotion::AnyScriptModel finger2;
    std::string pending_operation;
    std::istringstream in(macro);
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        say("#### Macro command > " + line);
        std::string arg;
        if (line.rfind("load ", 0) == 0 && quoted_after(line, "load", arg)) {
            main_file = fs::path(arg);
            say("# =====================================================================================");
            say("");
            say("# Loading AnyScript");
            say("Main file loading: \"" + fs::absolute(main_file).string() + "\"");
            if (!fs::is_regular_file(main_file)) {
                say("ERROR(SCR.PRS9) : " + arg + " : File not found");
                say("Model loading skipped");
                continue;
            }
            for (const char* step :
                 {"Scanning...", "Parsing...", "Constructing model tree...", "Linking identifiers...",
                  "Evaluating constants...", "Configuring model...", "Evaluating model..."})
                say(std::string("## ") + step);
            // nStep of the study: comments and strings do not count.
            std::string text =
                std::regex_replace(slurp(main_file), std::regex(R"(//[^\n]*|/\*[\s\S]*?\*/|"[^"\n]*")"), " ");
            std::smatch m;
            if (std::regex_search(text, m, std::regex(R"(\bnStep\s*=\s*(?:DesignVar\s*\(\s*)?(\d+))")))
                nstep = std::stol(m[1]);
            fs::path f2 = main_file.parent_path() / "Model" / "InterpolVec" / "Finger2.any";
            if (!fs::exists(f2)) {
                say("ERROR(SCR.PRS11) : " + f2.string() + " : Include file not found");
                say("Model loading skipped");
                continue;
            }
            finger2 = rosemotion::read_anyscript(f2.string());
            say("## Loading finished successfully.");
            say("Elapsed Time : 0.015000");
            loaded = true;
        } else if (line.rfind("operation ", 0) == 0) {
            pending_operation = line.substr(10);
        } else if (line == "run") {
            if (!loaded) {
                say("ERROR : " + pending_operation + " : no model is loaded");
                continue;
            }
            if (std::getenv("FAKE_ANYBODYCON_CRASH")) {
                say("0.0) Operation Sequence: (Operation: " + pending_operation + "):");
                std::fflush(stdout);
                std::abort();
            }
            if (sleep_s && !slept) {
                slept = true;
                std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(sleep_s)));
            }
            say("");
            say("0.0) Operation Sequence: (Operation: " + pending_operation + "):");
            for (long s = 0; s < std::min(nstep, 3L); ++s)
                say("0." + std::to_string(s) + ") ...time step " + std::to_string(s) + " of " + std::to_string(nstep));
            if (error && pending_operation.find("InverseDynamics") != std::string::npos)
                say("ERROR(OBJ.MCH.KIN3) : Finger2.any(3) : MCP2 : Kinematic analysis failed in time step 1");
            say("1.0) ...Inverse dynamic analysis completed");
        } else if (line.rfind("classoperation ", 0) == 0) {
            std::string rest = line.substr(15);
            std::string object = rest.substr(0, rest.find(' '));
            if (!loaded) {
                say("ERROR : " + object + " : no model is loaded");
                continue;
            }
            if (rest.find("\"Dump\"") != std::string::npos) {
                if (object.size() > 6 && object.compare(object.size() - 6, 6, ".nStep") == 0) {
                    say(object + " = " + std::to_string(nstep) + ";");
                } else if (object.find("JointAngleOutputs") != std::string::npos) {
                    say("");
                    say(object + " = {...};");
                    for (const rosemotion::AnyItem* v : finger2.vectors()) {
                        std::string s = object + "." + v->name + " = {";
                        for (std::size_t k = 0; k < v->value.numbers.size(); ++k) {
                            if (k) s += (k % 8 == 0) ? ",\n  " : ", ";
                            char buf[32];
                            std::snprintf(buf, sizeof buf, "%.6f", v->value.numbers[k]);
                            s += buf;
                        }
                        say(s + "};");
                    }
                } else {
                    say(object + " = {0.0, 0.0, 0.0};");
                }
            } else if (rest.find("\"Save data\"") != std::string::npos && quoted_after(rest, "--file=", arg)) {
                const char* src = std::getenv("FAKE_ANYBODYCON_H5");
                if (!src) {
                    say("ERROR : stand-in AnyBodyCon: FAKE_ANYBODYCON_H5 not set");
                    continue;
                }
                fs::path dst(arg);
                std::error_code ec;
                fs::copy_file(src, dst, fs::copy_options::overwrite_existing, ec);
                if (ec)
                    say("ERROR : Save data : cannot write " + arg + " : " + ec.message());
                else
                    say("Saving output to " + arg);
            } else {
                say("ERROR : " + object + " : unknown class operation");
            }
        } else if (line == "exit") {
            say("Closing model...");
            say("Deleting last loaded model...");
            say("...Model deleted.");
            return exit_code;
        } else {
            say("ERROR : unknown command: " + line);
        }
    }
    return exit_code;
}
