// `rosemotion report` (docs/report.md 1): the report of the bundled
// recording opened in headless Chromium (Debian chromium; installed by
// ROSEMOTION_SETUP_CHROMIUM=1 scripts/setup.sh for this test only), its
// screenshot not blank, every embedded image decoding (our PNG decoder, a
// well-formedness check of the SVGs, and Chromium itself), and nothing
// external referenced. Bad input exits 2 and writes nothing.
#include "test_util.hpp"

#include "render/image.hpp"
#include "util/io_util.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <filesystem>
#include <set>

using testutil::run;
namespace fs = std::filesystem;

namespace {

const std::string kBundled = std::string(ROSEMOTION_TEST_SOURCE) + "/../assets/pinch-57fps.json.lz";

std::string decode_base64(const std::string& s) {
    std::string out;
    int val = 0, bits = -8;
    for (char c : s) {
        const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* p = std::strchr(k, c);
        if (c == '=' || !p || !c) break;
        val = (val << 6) + static_cast<int>(p - k);
        bits += 6;
        if (bits >= 0) {
            out.push_back(static_cast<char>((val >> bits) & 0xFF));
            bits -= 8;
        }
    }
    return out;
}

struct Embedded {
    std::string mime, bytes;
};

// (Plain searches: std::regex recurses per character and overflows the
// stack on a data: URI of a few hundred kB.)
std::vector<Embedded> embedded_images(const std::string& html) {
    std::vector<Embedded> out;
    const std::string key = "src=\"data:";
    for (std::size_t at = html.find("<img "); at != std::string::npos; at = html.find("<img ", at + 1)) {
        const std::size_t src = html.find(key, at);
        const std::size_t semi = html.find(";base64,", src);
        const std::size_t end = html.find('"', semi);
        if (src == std::string::npos || semi == std::string::npos || end == std::string::npos) break;
        out.push_back({html.substr(src + key.size(), semi - src - key.size()),
                       decode_base64(html.substr(semi + 8, end - semi - 8))});
    }
    return out;
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// Anything a browser would fetch: src= or href= not to data: or a
// fragment, url( not to data:, @import, and http(s) addresses other than
// the SVG namespace name.
constexpr const char* kSvgNs = "http://www.w3.org/2000/svg\"";
std::vector<std::string> external_references(const std::string& text) {
    const std::string t = lower(text);
    std::vector<std::string> found;
    for (const std::string key : {"src=", "href=", "url("})
        for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + 1)) {
            std::size_t v = at + key.size();
            while (v < t.size() && (t[v] == '"' || t[v] == '\'' || t[v] == ' ')) ++v;
            if (t.compare(v, 5, "data:") != 0 && t.compare(v, 1, "#") != 0) found.push_back(t.substr(at, 60));
        }
    if (t.find("@import") != std::string::npos) found.push_back("@import");
    for (const std::string key : {"http://", "https://"})
        for (std::size_t at = t.find(key); at != std::string::npos; at = t.find(key, at + 1))
            if (t.compare(at, std::strlen(kSvgNs), kSvgNs) != 0) found.push_back(t.substr(at, 60));
    return found;
}

// Tags balance, the root is <svg> with xmlns, width and height.
bool svg_well_formed(const std::string& svg, std::string& why) {
    if (svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" width=", 0) != 0) return why = "root", false;
    std::vector<std::string> open;
    for (std::size_t at = svg.find('<'); at != std::string::npos; at = svg.find('<', at + 1)) {
        const std::size_t end = svg.find('>', at);
        if (end == std::string::npos) return why = "unclosed tag", false;
        const std::string tag = svg.substr(at + 1, end - at - 1);
        const std::string name = tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" />", 1) - (tag[0] == '/'));
        if (tag[0] == '/') {
            if (open.empty() || open.back() != name) return why = "mismatched </" + name + ">", false;
            open.pop_back();
        } else if (tag.back() != '/') {
            open.push_back(name);
        }
    }
    for (std::size_t at = svg.find('&'); at != std::string::npos; at = svg.find('&', at + 1))
        if (svg.compare(at, 5, "&amp;") && svg.compare(at, 4, "&lt;") && svg.compare(at, 4, "&gt;") &&
            svg.compare(at, 6, "&quot;"))
            return why = "bare &", false;
    return open.empty() ? true : (why = "unclosed <" + open.back() + ">", false);
}

bool have_chromium() { return run({"/bin/sh", "-c", "command -v chromium"}).exit_code == 0; }

std::vector<std::string> chromium(const std::vector<std::string>& extra) {
    std::vector<std::string> argv = {
        "chromium",          "--headless",     "--no-sandbox",         "--disable-gpu",
        "--hide-scrollbars", "--no-first-run", "--disable-extensions", "--disable-background-networking"};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return argv;
}

}  // namespace

TEST_CASE("report: the bundled recording's report in headless Chromium, every image decoding, nothing external") {
    REQUIRE_MESSAGE(have_chromium(),
                    "chromium is not installed: run scripts/test.sh or ROSEMOTION_SETUP_CHROMIUM=1 scripts/setup.sh "
                    "(Debian chromium, "
                    "for this test only)");
    const std::string dir = testutil::scratch_dir("report");
    const std::string html_path = dir + "/report.html";
    // With an AnyBody results file and a comparison of the recording with itself.
    auto r = run({testutil::exe(), "report", kBundled, "--out", html_path, "--anybody",
                  testutil::data("corpus/anybody/test.anydata.h5"), "--compare", kBundled});
    REQUIRE_MESSAGE(r.exit_code == 0, r.err);
    const std::string html = rosemotion::read_file(html_path);
    for (const char* section : {"The take", "Tracking quality", "Contact sheet", "Snapshots", "Joint angles",
                                "Range of motion", "AnyBody outputs", "Comparison with a reference"})
        CHECK_MESSAGE(html.find(std::string("<h2>") + section + "</h2>") != std::string::npos, section);
    CHECK(html.find("@page { size: A4") != std::string::npos);
    CHECK(html.find("RMSE</th><td>0.000") != std::string::npos);        // itself: no difference
    CHECK(html.find("Leap service 2.0.0+15368") != std::string::npos);  // the device

    // Every image decodes; nothing is fetched from anywhere.
    const auto images = embedded_images(html);
    int png = 0, svg = 0;
    for (std::size_t i = 0; i < images.size(); ++i) {
        if (images[i].mime == "image/png") {
            const auto img = rosemotion::render::decode_png(images[i].bytes, "image " + std::to_string(i));
            CHECK(img.width >= 320);
            ++png;
        } else {
            REQUIRE(images[i].mime == "image/svg+xml");
            std::string why;
            CHECK_MESSAGE(svg_well_formed(images[i].bytes, why), "image " << i << ": " << why);
            const auto refs = external_references(images[i].bytes);
            CHECK_MESSAGE(refs.empty(), "image " << i << ": " << (refs.empty() ? "" : refs.front()));
            ++svg;
        }
    }
    CHECK(png >= 1 + 3);      // the contact sheet and at least start, middle, end
    CHECK(svg >= 1 + 5 + 1);  // quality, five fingers, an AnyBody series
    const auto ext = external_references(html);
    CHECK_MESSAGE(ext.empty(), (ext.empty() ? "" : ext.front()));

    // Chromium: every <img> loaded with a size (a script added to a copy
    // reports it into the DOM it dumps) ...
    std::string checked = html;
    checked.replace(checked.find("</body>"), 7,
                    "<script>window.addEventListener('load',()=>{const im=[...document.images];"
                    "document.body.setAttribute('data-check',im.length+'/'+im.filter(i=>i.complete&&"
                    "i.naturalWidth>0).length)})</script></body>");
    rosemotion::write_file_atomic(dir + "/checked.html", checked);
    auto dom = run(chromium({"--virtual-time-budget=20000", "--dump-dom", "file://" + dir + "/checked.html"}));
    REQUIRE_MESSAGE(dom.exit_code == 0, dom.err);
    const std::string expect = "data-check=\"" + std::to_string(images.size()) + "/" + std::to_string(images.size());
    CHECK_MESSAGE(dom.out.find(expect) != std::string::npos, "expected " << expect);

    // ... and its screenshot of the page is not blank (looked at: see the path).
    const std::string shot = std::string(ROSEMOTION_IMAGE_OUT) + "/report_chromium.png";
    fs::create_directories(ROSEMOTION_IMAGE_OUT);
    auto s = run(chromium({"--window-size=900,3000", "--screenshot=" + shot, "file://" + html_path}));
    REQUIRE_MESSAGE(s.exit_code == 0, s.err);
    const auto img = rosemotion::render::read_png(shot);
    REQUIRE(img.width == 900);
    long ink = 0;
    std::set<int> colours;
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto* p = img.pixel(x, y);
            if (p[0] < 230 || p[1] < 230 || p[2] < 230) ++ink;
            colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
        }
    MESSAGE("screenshot " << shot << ": " << 100.0 * ink / (img.width * img.height) << " % ink, " << colours.size()
                          << " colours");
    CHECK(ink > img.width * img.height / 20);
    CHECK(colours.size() > 200);
}

TEST_CASE("report: bad input exits 2 naming the file and writes nothing") {
    const std::string dir = testutil::scratch_dir("report-bad");
    const std::string out = dir + "/r.html";
    auto r = run({testutil::exe(), "report", kBundled, "--range", "100:500", "--out", out});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find("pinch-57fps.json.lz: --range 100:500 is outside") != std::string::npos, r.err);
    r = run({testutil::exe(), "report", kBundled, "--snapshot", "134", "--out", out});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--snapshot 134 is outside the input's 133 frames") != std::string::npos);
    const std::string bvh = testutil::list_dir(testutil::data("corpus/bvh"), ".bvh").at(0);
    r = run({testutil::exe(), "report", bvh, "--out", out});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find("a BVH file has no tracking data") != std::string::npos, r.err);
    const std::string broken = dir + "/broken.csv";
    rosemotion::write_file_atomic(broken, "t,x,y,x,y,x,y\n0,1,2,3,4,5,6\n0.1,1,2,3,4,5,oops\n");
    r = run({testutil::exe(), "report", kBundled, "--compare", broken, "--out", out});
    CHECK(r.exit_code == 2);
    CHECK_MESSAGE(r.err.find(broken + ":3:") != std::string::npos, r.err);
    CHECK_FALSE(fs::exists(out));
}
