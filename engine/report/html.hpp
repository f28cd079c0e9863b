// Pieces of the self-contained HTML the reports are (docs/report.md 1):
// escaping, base64 data: URIs, and the page's print-friendly style.
#pragma once

#include <string>
#include <string_view>

namespace rosemotion::report {

/// Text for HTML content and attribute values (& < > " ' escaped).
std::string html_escape(std::string_view text);
/// Standard base64 (RFC 4648, with padding).
std::string base64(std::string_view bytes);
/// "data:MIME;base64,..." of the bytes.
std::string data_uri(std::string_view mime, std::string_view bytes);
/// An <img> of embedded bytes (PNG or SVG) with alt text and CSS class.
std::string embedded_img(std::string_view mime, std::string_view bytes, std::string_view alt,
                         std::string_view css_class = "plot");

/// The report's <head> content after <title>: an A4 print style sheet
/// (no web fonts, no external reference) shared by every report.
const char* report_style();

}  // namespace rosemotion::report
