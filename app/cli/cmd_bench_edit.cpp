// `rosemotion bench edit`: the editable take on a 1-hour 120 Hz take
// (432,000 source frames): cut, undo and redo with the journal written and
// flushed (fdatasync) after each, without flushing, and in memory only;
// opening an edit (header, base state, journal replay; the source's load and
// hash apart); saving (compaction); the history's memory; the hash rate.
// Prints figures; asserts nothing.
#include "commands.hpp"

#include "edit/edit_file.hpp"

#include <unistd.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>

namespace rosemotion::app {

namespace {

struct EditBenchArgs {
    int frames = 432000;
    double rate_hz = 120;
    int steps = 500;
    int journal = 2000;
    std::string source;
    std::string workdir;
};

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Stats {
    double p50 = 0, p99 = 0, max = 0;
};
Stats stats_ms(std::vector<double> v) {
    Stats s;
    if (v.empty()) return s;
    std::sort(v.begin(), v.end());
    auto at = [&](double p) { return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)] * 1e3; };
    s.p50 = at(0.5);
    s.p99 = at(0.99);
    s.max = v.back() * 1e3;
    return s;
}

void print_row(const char* what, const Stats& s, const char* goal) {
    std::printf("  %-34s p50 %8.4f ms  p99 %8.4f ms  max %8.4f ms  %s\n", what, s.p50, s.p99, s.max, goal);
}

/// `steps` cuts of one second at random places, then as many undos and redos, timed one by one.
void bench_cut_undo(EditSession& s, int steps, unsigned seed, const char* mode) {
    std::mt19937 rng(seed);
    std::vector<double> cut, undo, redo;
    for (int i = 0; i < steps; ++i) {
        int n = s.clip().frames();
        int a = std::uniform_int_distribution<int>(0, n - 121)(rng);
        double t0 = now_s();
        s.cut(a, a + 119);
        cut.push_back(now_s() - t0);
    }
    std::size_t segments = s.clip().segments().size();
    for (int i = 0; i < steps; ++i) {
        double t0 = now_s();
        s.undo();
        undo.push_back(now_s() - t0);
    }
    for (int i = 0; i < steps; ++i) {
        double t0 = now_s();
        s.redo();
        redo.push_back(now_s() - t0);
    }
    std::printf("%s (%d cuts of 120 frames, clip ends with %zu segments):\n", mode, steps, segments);
    print_row("cut", stats_ms(cut), "(goal <= 1 ms)");
    print_row("undo", stats_ms(undo), "(goal <= 1 ms)");
    print_row("redo", stats_ms(redo), "");
}

/// A realistic journal: cuts, markers, in/out drags (merged), undos.
void fill_journal(EditSession& s, int lines, unsigned seed) {
    std::mt19937 rng(seed);
    for (int i = 0; i < lines;) {
        int n = s.clip().frames();
        int k = static_cast<int>(rng() % 10);
        int a = std::uniform_int_distribution<int>(0, n - 500)(rng);
        if (k < 4) {
            s.cut(a, a + 119);
            ++i;
        } else if (k < 6) {
            s.add_marker(a, "marker " + std::to_string(i));
            ++i;
        } else if (k < 9) {
            s.begin_gesture();
            for (int d = 0; d < 20 && i < lines; ++d, ++i) s.set_in_out(a, a + 100 + d * 10);
            s.end_gesture();
        } else if (s.can_undo()) {
            s.undo();
            ++i;
        }
    }
}

int run_bench_edit(const EditBenchArgs& a) {
    namespace fs = std::filesystem;
    std::string dir = a.workdir.empty()
                          ? fs::temp_directory_path().string() + "/rosemotion-bench-edit-" + std::to_string(getpid())
                          : a.workdir;
    fs::create_directories(dir);
    auto timeline = TimestampTimeline::uniform(a.frames, a.rate_hz);
    std::printf("rosemotion bench edit: a take of %d frames at %g Hz (%.0f s); journal in %s\n\n", a.frames, a.rate_hz,
                a.frames / a.rate_hz, dir.c_str());

    // The source file only matters for its hash here: a small stand-in.
    std::string source = dir + "/source.bin";
    {
        std::FILE* f = std::fopen(source.c_str(), "wb");
        if (!f) throw std::runtime_error(source + ": cannot create");
        std::fputs("stand-in source for bench edit\n", f);
        std::fclose(f);
    }

    // ---- 1. cut / undo / redo ------------------------------------------------------
    {
        EditSession mem(timeline);
        bench_cut_undo(mem, a.steps, 1, "in memory, no journal");
    }
    for (JournalSync sync : {JournalSync::None, JournalSync::Background, JournalSync::Data}) {
        EditOpenOptions o;
        o.sync = sync;
        auto f = EditFile::create(dir + "/cut.rmedit", source, timeline, o);
        bench_cut_undo(f->session(), a.steps, 1,
                       sync == JournalSync::Data         ? "journal, write + fdatasync before returning"
                       : sync == JournalSync::Background ? "journal, write + fdatasync on the flusher (default)"
                                                         : "journal, write only");
    }

    // ---- 2. open an edit: header + replay of a journal ---------------------------------
    std::printf("\nopen an edit (edit part only: header, base state, journal replay; no source load or hash):\n");
    {
        EditOpenOptions o;
        o.sync = JournalSync::None;
        auto f = EditFile::create(dir + "/open.rmedit", source, timeline, o);
        fill_journal(f->session(), a.journal, 2);
        EditState expect = f->session().state();
        std::int64_t bytes = static_cast<std::int64_t>(fs::file_size(dir + "/open.rmedit"));
        const History& h = f->session().history();
        std::printf("  journal: %d lines, %.1f KiB; history %d steps (%d undone), %zu segments, %zu markers\n",
                    a.journal, static_cast<double>(bytes) / 1024, h.done_count(), h.undone_count(),
                    f->session().clip().segments().size(), f->session().clip().markers().size());
        std::vector<double> opens;
        for (int i = 0; i < 5; ++i) {
            double t0 = now_s();
            auto g = EditFile::open_with_source(dir + "/open.rmedit", timeline, f->source(), o);
            opens.push_back(now_s() - t0);
            if (!(g->session().state() == expect)) throw std::runtime_error("replayed edit differs");
        }
        Stats so = stats_ms(opens);
        std::printf("  open + replay                      best %8.2f ms  median %8.2f ms\n",
                    *std::min_element(opens.begin(), opens.end()) * 1e3, so.p50);
        double t0 = now_s();
        f->save();
        double save_s = now_s() - t0;
        std::int64_t compact = static_cast<std::int64_t>(fs::file_size(dir + "/open.rmedit"));
        t0 = now_s();
        auto g = EditFile::open_with_source(dir + "/open.rmedit", timeline, f->source(), o);
        double reopen_s = now_s() - t0;
        std::printf("  save (compaction, temp + rename)   %8.2f ms -> %.1f KiB; open compacted %8.2f ms\n",
                    save_s * 1e3, static_cast<double>(compact) / 1024, reopen_s * 1e3);

        // ---- 3. memory of the history ---------------------------------------------------
        std::printf("\nmemory (what the commands hold for undo; frames are never copied):\n");
        std::printf("  history: %zu bytes for %d steps (%.0f bytes/step), budget %zu bytes\n", h.bytes(),
                    h.done_count() + h.undone_count(),
                    static_cast<double>(h.bytes()) / std::max(1, h.done_count() + h.undone_count()), h.budget_bytes());
        std::printf("  edit state (clips, markers): %zu bytes\n", f->session().state().memory_bytes());
        std::printf("  timestamps of the stand-in timeline: %zu bytes (the frame store's, not the edit's)\n",
                    static_cast<std::size_t>(a.frames) * sizeof(std::int64_t));
    }

    // ---- 4. hash rate -----------------------------------------------------------------------
    {
        std::vector<unsigned char> buf(std::size_t{256} << 20);
        for (std::size_t i = 0; i < buf.size(); ++i) buf[i] = static_cast<unsigned char>(i * 2654435761u >> 13);
        double t0 = now_s();
        std::uint64_t h = xxh64(buf.data(), buf.size());
        double dt = now_s() - t0;
        std::printf("\nsource hash (XXH64) in memory: %.2f GB/s (256 MiB in %.1f ms, %s)\n",
                    static_cast<double>(buf.size()) / dt * 1e-9, dt * 1e3, hash_text(h).c_str());
        if (!a.source.empty()) {
            std::int64_t bytes = 0;
            t0 = now_s();
            h = hash_file(a.source, &bytes);
            dt = now_s() - t0;
            std::printf("source hash of %s: %.1f MB in %.1f ms (%.2f GB/s)\n", a.source.c_str(),
                        static_cast<double>(bytes) * 1e-6, dt * 1e3, static_cast<double>(bytes) / dt * 1e-9);
        }
    }
    if (a.workdir.empty()) fs::remove_all(dir);
    return 0;
}

}  // namespace

void add_bench_edit_command(CLI::App& bench, CommandRunner& run) {
    auto* cmd = bench.add_subcommand("edit",
                                     "Edit commands on a 1-hour 120 Hz take: cut, undo and redo with the journal, "
                                     "opening and saving an edit, history memory");
    auto a = std::make_shared<EditBenchArgs>();
    cmd->add_option("--frames", a->frames, "source frames")->check(CLI::Range(10000, 100000000))->capture_default_str();
    cmd->add_option("--rate", a->rate_hz, "frame rate, Hz")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--steps", a->steps, "cuts, undos and redos timed")
        ->check(CLI::Range(1, 5000))
        ->capture_default_str();
    cmd->add_option("--journal", a->journal, "journal lines of the edit opened")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    cmd->add_option("--source", a->source, "also hash this file (a real take) and print the rate")
        ->check(CLI::ExistingFile);
    cmd->add_option("--workdir", a->workdir, "keep the edit files in this folder (default: a temporary one, removed)");
    cmd->callback([&run, a] { run = [a] { return run_bench_edit(*a); }; });
}

}  // namespace rosemotion::app
