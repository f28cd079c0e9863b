// HTML escaping, base64 and the report style sheet (docs/report.md 1).
#include "report/html.hpp"

namespace rosemotion::report {

std::string html_escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&#39;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string base64(std::string_view bytes) {
    static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                           static_cast<unsigned char>(bytes[i + 2]);
        out += k[v >> 18];
        out += k[(v >> 12) & 63];
        out += k[(v >> 6) & 63];
        out += k[v & 63];
    }
    if (i < bytes.size()) {
        unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        out += k[v >> 18];
        out += k[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

std::string data_uri(std::string_view mime, std::string_view bytes) {
    return "data:" + std::string(mime) + ";base64," + base64(bytes);
}

std::string embedded_img(std::string_view mime, std::string_view bytes, std::string_view alt,
                         std::string_view css_class) {
    return "<img class=\"" + std::string(css_class) + "\" alt=\"" + html_escape(alt) + "\" src=\"" +
           data_uri(mime, bytes) + "\">";
}

const char* report_style() {
    return R"css(<style>
@page { size: A4; margin: 14mm 12mm; }
html { background: #fff; }
body { font-family: "DejaVu Sans", Verdana, sans-serif; color: #212429; font-size: 10.5pt; line-height: 1.35;
       max-width: 186mm; margin: 0 auto; padding: 8mm 0; }
h1 { font-size: 17pt; margin: 0 0 2mm; }
h2 { font-size: 12.5pt; margin: 7mm 0 2mm; border-bottom: 1px solid #c9ced6; padding-bottom: 1mm;
     break-after: avoid; }
p.sub { color: #5c6370; margin: 0 0 4mm; }
table { border-collapse: collapse; margin: 2mm 0; font-size: 9.5pt; }
th, td { border-bottom: 1px solid #e1e4e9; padding: 1mm 3mm 1mm 0; text-align: left; vertical-align: top; }
td.n { text-align: right; font-variant-numeric: tabular-nums; }
table.rom th { text-align: right; } table.rom th:first-child { text-align: left; }
figure { margin: 2mm 0 4mm; break-inside: avoid; page-break-inside: avoid; }
figcaption { font-size: 9pt; color: #5c6370; margin-top: 1mm; }
img.plot, img.sheet { width: 100%; height: auto; display: block; }
.snaps { display: flex; flex-wrap: wrap; gap: 3mm; }
.snaps figure { width: calc(33.3% - 2mm); margin: 0; }
.snaps img { width: 100%; height: auto; display: block; border: 1px solid #e1e4e9; }
.note { color: #8a4b08; }
@media print { body { padding: 0; max-width: none; } h2 { break-before: auto; } }
</style>
)css";
}

}  // namespace rosemotion::report
