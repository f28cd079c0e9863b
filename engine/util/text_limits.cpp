#include "util/text_limits.hpp"

#include "util/error.hpp"

namespace rosemotion {

std::size_t json_nesting_beyond(std::string_view json, int max_depth) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < json.size(); ++i) {
        const char c = json[i];
        if (in_string) {
            if (c == '\\')
                ++i;  // the escaped character cannot end the string
            else if (c == '"')
                in_string = false;
            continue;
        }
        if (c == '"') {
            in_string = true;
        } else if (c == '{' || c == '[') {
            if (++depth > max_depth) return i;
        } else if (c == '}' || c == ']') {
            if (depth > 0) --depth;
        }
    }
    return std::string_view::npos;
}

void check_json_nesting(std::string_view json, const std::string& file, std::int64_t line_offset, int max_depth) {
    const std::size_t at = json_nesting_beyond(json, max_depth);
    if (at == std::string_view::npos) return;
    const TextLocation loc = locate(json.data(), json.data() + at);
    throw InputError(file, "JSON nested deeper than " + std::to_string(max_depth) + " levels", loc.line + line_offset,
                     loc.column);
}

}  // namespace rosemotion
