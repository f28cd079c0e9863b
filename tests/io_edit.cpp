// The edit file (.rmedit): journal and reopen, compaction on save, the
// journal after kill -9, an incomplete last line, a newer format version, a
// changed source, the XXH64 content hash. The source is a real recording of
// the corpus, copied beside the edit.
#include "test_util.hpp"

#include "edit/edit_file.hpp"
#include "formats/take/take_file.hpp"
#include "util/error.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <random>

using namespace rosemotion;
namespace fs = std::filesystem;

namespace {

std::shared_ptr<const FrameTimeline> load_timeline(const std::string& path) {
    Take t = read_take_or_recording(path);
    std::vector<std::int64_t> ts;
    for (const Frame& f : t.frames) ts.push_back(f.timestamp_us);
    return std::make_shared<const TimestampTimeline>(std::move(ts));
}

/// A scratch folder with a copy of a corpus recording; returns its path.
std::string copy_source(const std::string& dir) {
    std::string dst = dir + "/grab.json.lz";
    fs::copy_file(testutil::data("corpus/leap/grab.json.lz"), dst, fs::copy_options::overwrite_existing);
    return dst;
}

int count_lines(const std::string& path) {
    std::string t = read_file(path);
    return static_cast<int>(std::count(t.begin(), t.end(), '\n'));
}

SessionOptions no_merge() {
    SessionOptions o;
    auto t = std::make_shared<double>(0);
    o.clock = [t] { return *t += 100; };  // every command far from the last: never merges
    return o;
}

/// One pseudo-random edit step chosen from the session's state and `rng`
/// (the same seed on the same source gives the same sequence).
void random_step(EditSession& s, std::mt19937& rng) {
    int n = s.clip().frames();
    int k = std::uniform_int_distribution<int>(0, 9)(rng);
    int a = std::uniform_int_distribution<int>(0, n - 1)(rng);
    int len = std::uniform_int_distribution<int>(0, 6)(rng);
    int b = std::min(n - 1, a + len);
    if (k == 0 && s.can_undo()) {
        s.undo();
    } else if (k == 1 && s.can_redo()) {
        s.redo();
    } else if (k <= 4 && n > 20 && b - a + 1 < n) {
        s.cut(a, b);
    } else if (k == 5) {
        s.set_in_out(a, b);
    } else if (k == 6) {
        s.add_marker(a, "m" + std::to_string(a));
    } else if (k == 7 && !s.clip().markers().empty()) {
        s.move_marker(s.clip().markers().front().id, a);
    } else if (k == 8 && n > 1 && a > 0 && s.state().clips.size() < 4) {
        s.split(a);
    } else {
        s.select_clip(static_cast<int>(rng() % s.state().clips.size()));
    }
}

}  // namespace

TEST_CASE("edit file: XXH64 matches the reference implementation") {
    CHECK(xxh64("", 0) == 0xef46db3751d8e999ULL);
    CHECK(xxh64("abc", 3) == 0x44bc2cf5ad770999ULL);
    CHECK(xxh64("rosemotion", 10) == 0x3aa2cff062ce7b8eULL);
    // 3 MiB + 13 bytes read in 1 MiB blocks: the streaming path and the tail.
    std::string dir = testutil::scratch_dir("edit_hash");
    std::string bytes(3 * 1048576 + 13, '\0');
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 7 + 3) & 255);
    write_file_atomic(dir + "/p.bin", bytes);
    std::int64_t size = 0;
    CHECK(hash_file(dir + "/p.bin", &size) == 0x8dabf6cf022326c0ULL);  // xxhsum -H1
    CHECK(size == static_cast<std::int64_t>(bytes.size()));
    CHECK(xxh64(bytes.data(), 1000) == 0x5f235fa033f1a3fbULL);
    CHECK(hash_text(0xef46db3751d8e999ULL) == "xxh64:ef46db3751d8e999");
}

TEST_CASE("edit file: every command is journaled, reopening replays it with its history") {
    std::string dir = testutil::scratch_dir("edit_journal");
    std::string src = copy_source(dir);
    std::string path = dir + "/grab.rmedit";
    EditState state;
    std::vector<std::string> labels;
    {
        auto f = EditFile::create(path, src, load_timeline(src), EditOpenOptions{false, JournalSync::Data, no_merge()});
        EditSession& s = f->session();
        s.set_in_out(20, 80);
        int m = s.add_marker(100, "grip");
        s.cut(s.clip().in(), s.clip().out());
        s.add_marker(5, "start");
        s.rename_marker(m, "unused");
        s.undo();
        s.split(40);
        s.set_reference(ReferenceMode::AnyBodyHorizontal);
        s.undo();
        s.redo();
        s.undo();
        state = s.state();
        for (int i = 0; i < s.history().done_count(); ++i) labels.push_back(s.history().done(i).label());
        CHECK(count_lines(path) == 1 + 11);
    }
    auto g = EditFile::open(path, load_timeline);
    CHECK(g->warnings().empty());
    CHECK(g->session().state() == state);
    REQUIRE(g->session().history().done_count() == static_cast<int>(labels.size()));
    for (std::size_t i = 0; i < labels.size(); ++i)
        CHECK(g->session().history().done(static_cast<int>(i)).label() == labels[i]);
    CHECK(g->session().can_redo());
    g->session().redo();
    CHECK(g->session().state().settings.reference == ReferenceMode::AnyBodyHorizontal);
    EditHeader h = EditFile::read_header(path);
    CHECK(h.version == kEditFormatVersion);
    CHECK(h.stored_path == "grab.json.lz");  // relative to the edit file
    CHECK(h.source.frames == g->session().source().frame_count());
}

TEST_CASE("edit file: save compacts the journal and keeps the history and the redo steps") {
    std::string dir = testutil::scratch_dir("edit_save");
    std::string src = copy_source(dir);
    std::string path = dir + "/e.rmedit";
    auto f = EditFile::create(path, src, load_timeline(src), EditOpenOptions{false, JournalSync::Data, no_merge()});
    EditSession& s = f->session();
    for (int i = 0; i < 5; ++i) s.cut(10, 12);
    s.begin_gesture();
    for (int i = 0; i < 40; ++i) s.set_in_out(0, 20 + i);  // one merged step, 40 journal lines
    s.end_gesture();
    s.undo(2);
    CHECK(count_lines(path) == 1 + 5 + 40 + 1);
    EditState state = s.state();
    f->save();
    CHECK_FALSE(s.modified());
    // Header, 4 kept steps, 2 undone steps and one undo.
    CHECK(count_lines(path) == 1 + 4 + 2 + 1);
    auto g = EditFile::open(path, load_timeline);
    CHECK(g->session().state() == state);
    CHECK(g->session().history().done_count() == 4);
    CHECK(g->session().history().undone_count() == 2);
    g->session().redo(2);
    CHECK(g->session().clip().out() == 59);
    // Save as: the journal continues in the new file, source path relative to it.
    fs::create_directories(dir + "/sub");
    g->save_as(dir + "/sub/moved.rmedit");
    g->session().cut(0, 0);
    auto h = EditFile::open(dir + "/sub/moved.rmedit", load_timeline);
    CHECK(h->session().state() == g->session().state());
    CHECK(EditFile::read_header(dir + "/sub/moved.rmedit").stored_path == "../grab.json.lz");
}

TEST_CASE("edit file: after kill -9 the reopened edit has every command that returned") {
    std::string dir = testutil::scratch_dir("edit_kill");
    std::string src = copy_source(dir);
    auto timeline = load_timeline(src);
    const unsigned pick_seed = std::random_device{}();
    INFO("kill points from seed " << pick_seed);
    std::mt19937 pick(pick_seed);
    for (int round = 0; round < 6; ++round) {
        std::string path = dir + "/k" + std::to_string(round) + ".rmedit";
        const unsigned seed = 100 + static_cast<unsigned>(round);
        EditFile::create(path, src, timeline, EditOpenOptions{false, JournalSync::Data, no_merge()});
        int fds[2];
        REQUIRE(pipe(fds) == 0);
        pid_t child = fork();
        REQUIRE(child >= 0);
        if (child == 0) {
            ::close(fds[0]);
            try {
                // Both modes that flush: before returning, and on the flusher thread.
                JournalSync sync = round % 2 ? JournalSync::Background : JournalSync::Data;
                auto f = EditFile::open_with_source(path, timeline, EditSourceRef{},
                                                    EditOpenOptions{false, sync, no_merge()});
                std::mt19937 rng(seed);
                for (int i = 1; i <= 100000; ++i) {
                    random_step(f->session(), rng);
                    if (::write(fds[1], &i, sizeof i) != sizeof i) ::_exit(3);  // acknowledged after it returned
                }
            } catch (...) {
                ::_exit(4);
            }
            ::_exit(0);
        }
        ::close(fds[1]);
        const int kill_after = std::uniform_int_distribution<int>(1, 400)(pick);
        int acked = 0, v = 0;
        while (acked < kill_after && ::read(fds[0], &v, sizeof v) == sizeof v) acked = v;
        ::usleep(std::uniform_int_distribution<int>(0, 3000)(pick));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        while (::read(fds[0], &v, sizeof v) == sizeof v) acked = v;  // acks written before the kill
        ::close(fds[0]);
        REQUIRE(WIFSIGNALED(status));
        INFO("round " << round << ": " << acked << " commands acknowledged");

        auto f = EditFile::open(
            path, [&](const std::string&) { return timeline; }, EditOpenOptions{false, JournalSync::Data, no_merge()});
        const int journaled = EditFile::read_header(path).journal_lines;
        // Each step is one journal line; at most one more than acknowledged
        // (written, killed before the acknowledgement).
        CHECK(journaled >= acked);
        CHECK(journaled <= acked + 1);
        EditSession expect(timeline, no_merge());
        std::mt19937 rng(seed);
        for (int i = 0; i < journaled; ++i) random_step(expect, rng);
        CHECK(f->session().state() == expect.state());
        CHECK(f->session().history().done_count() == expect.history().done_count());
        CHECK(f->session().history().undone_count() == expect.history().undone_count());
    }
}

TEST_CASE("edit file: an incomplete last line is dropped with a warning") {
    std::string dir = testutil::scratch_dir("edit_torn");
    std::string src = copy_source(dir);
    std::string path = dir + "/t.rmedit";
    EditState state;
    {
        auto f = EditFile::create(path, src, load_timeline(src), EditOpenOptions{false, JournalSync::Data, no_merge()});
        f->session().cut(5, 9);
        f->session().add_marker(12, "x");
        f->session().set_in_out(3, 30);
        state = f->session().state();
    }
    {
        std::ofstream out(path, std::ios::app | std::ios::binary);
        out << R"({"op":"cut","clip":0,"fi)";
    }
    auto f = EditFile::open(path, load_timeline);
    REQUIRE(f->warnings().size() == 1);
    CHECK(f->warnings()[0].find(":5: warning: ignored an incomplete last line") != std::string::npos);
    CHECK(f->session().state() == state);
    f->session().cut(0, 0);  // appends on a line of its own
    auto g = EditFile::open(path, load_timeline);
    CHECK(g->warnings().empty());
    CHECK(g->session().state() == f->session().state());
}

TEST_CASE("edit file: a bad line, a newer version and a foreign file are refused with file and line") {
    std::string dir = testutil::scratch_dir("edit_bad");
    std::string src = copy_source(dir);
    std::string path = dir + "/b.rmedit";
    {
        auto f = EditFile::create(path, src, load_timeline(src));
        f->session().cut(5, 9);
        f->session().cut(5, 9);
    }
    std::string text = read_file(path);
    std::size_t second = text.find('\n') + 1;
    std::size_t third = text.find('\n', second) + 1;

    // A complete line that is not JSON, in the middle: an error naming line 2.
    write_file_atomic(dir + "/mid.rmedit", text.substr(0, second) + "{\"op\":\"cut\",\n" + text.substr(third));
    try {
        EditFile::open(dir + "/mid.rmedit", load_timeline);
        FAIL("opened a corrupt journal");
    } catch (const InputError& e) {
        CHECK(e.line() == 2);
        CHECK(std::string(e.what()).find("mid.rmedit:2") != std::string::npos);
    }
    // A command that does not apply.
    write_file_atomic(dir + "/na.rmedit", text.substr(0, second) + R"({"op":"cut","clip":3,"first":0,"last":1})"
                                                                   "\n");
    CHECK_THROWS_WITH_AS(EditFile::open(dir + "/na.rmedit", load_timeline), doctest::Contains("na.rmedit:2"),
                         InputError);

    // Version 2: "written by a newer version".
    std::string newer = text;
    std::size_t v = newer.find("\"version\":1");
    REQUIRE(v != std::string::npos);
    newer.replace(v, 11, "\"version\":2");
    write_file_atomic(dir + "/newer.rmedit", newer);
    CHECK_THROWS_WITH_AS(EditFile::open(dir + "/newer.rmedit", load_timeline),
                         doctest::Contains("written by a newer version of rosemotion (edit format version 2"),
                         InputError);
    CHECK_THROWS_WITH_AS(EditFile::read_header(dir + "/newer.rmedit"), doctest::Contains("newer version"), InputError);

    // A number no double holds in the header (1e999: json::out_of_range, a
    // fuzz finding that escaped) and a float where an integer must be
    // (1e30 frames: the cast was undefined behaviour): errors on line 1.
    for (const char* bad : {"1e999", "1e30", "12.5e300"}) {
        std::string huge = text;
        const std::size_t f = huge.find("\"frames\":");
        REQUIRE(f != std::string::npos);
        const std::size_t e = huge.find_first_of(",}", f);
        huge.replace(f + 9, e - (f + 9), bad);
        write_file_atomic(dir + "/huge.rmedit", huge);
        CHECK_THROWS_WITH_AS(EditFile::read_header(dir + "/huge.rmedit"), doctest::Contains("huge.rmedit:1"),
                             InputError);
    }

    // Not an edit file at all.
    CHECK_THROWS_WITH_AS(EditFile::open(src, load_timeline), doctest::Contains("not"), InputError);
}

TEST_CASE("edit file: a changed source is an error unless accepted, then a warning") {
    std::string dir = testutil::scratch_dir("edit_hash_mismatch");
    std::string src = copy_source(dir);
    std::string path = dir + "/h.rmedit";
    {
        auto f = EditFile::create(path, src, load_timeline(src));
        f->session().cut(5, 9);
    }
    // Same size, one byte different: only the hash tells.
    std::string bytes = read_file(src);
    bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 1);
    write_file_atomic(dir + "/grab.json.lz", bytes);
    auto never = [](const std::string&) -> std::shared_ptr<const FrameTimeline> {
        throw std::logic_error("the source must not be loaded when its hash is wrong");
    };
    CHECK_THROWS_WITH_AS(EditFile::open(path, never), doctest::Contains("has changed since the edit was made"),
                         InputError);
    // Accepted: a warning, and the edit opens on what the loader gives (here
    // the original recording's frames, which the edit's segments fit).
    auto original = load_timeline(testutil::data("corpus/leap/grab.json.lz"));
    EditOpenOptions accept;
    accept.accept_changed_source = true;
    auto f = EditFile::open(
        path, [&](const std::string&) { return original; }, accept);
    REQUIRE(f->warnings().size() == 1);
    CHECK(f->warnings()[0].find("warning: its source") != std::string::npos);
    CHECK(f->session().clip().frames() == original->frame_count() - 5);
    // A missing source names both places looked at.
    fs::remove(dir + "/grab.json.lz");
    CHECK_THROWS_WITH_AS(EditFile::open(path, never), doctest::Contains("is missing"), InputError);
}
