// The editor's Open dialog, drawn with ImGui (no system dialog, so it looks
// and behaves the same in the window and headless): a list of the folder's
// sub-folders and of the files the engine reads (filtered by format), a
// column of places (home, the bundled recordings, the open file's folder,
// recently used folders), a typed path (Enter opens a file or goes into a
// folder) and Open / Cancel. It only chooses a path; the editor opens it.
#pragma once

#include <string>
#include <vector>

namespace rosemotion::editor {

/// One filter of the dialog: a label and the name endings it lets through
/// (lower case; empty: every file).
struct FileFilter {
    const char* label;
    std::vector<std::string> endings;
};

/// The filters, the first being every format the editor opens: Leap
/// recordings (.json, .json.lz, .jsonl), takes (.take), BVH (.bvh) and
/// edits (.rmedit); then each of those; then all files.
const std::vector<FileFilter>& file_filters();
/// True when `name` ends (case-insensitively) in one of the filter's endings.
bool filter_accepts(const FileFilter& filter, const std::string& name);

class FileBrowser {
public:
    struct Entry {
        std::string name;  ///< file or folder name (no path)
        bool folder = false;
    };
    struct Place {
        std::string label, path;
    };

    /// Opens the dialog in `dir` (a file: its folder; missing: the home
    /// folder) with these places in the left column.
    void open(const std::string& dir, std::vector<Place> places);
    bool is_open() const { return open_; }
    void close() { open_ = false; }
    /// Draws the dialog (a modal popup) while open. Returns the chosen file
    /// once (Open, a double click, Enter on a typed file path), else "".
    std::string draw();

    /// Shows the folder `dir` (absolute or relative to the current one);
    /// false (and a message in the dialog) when it cannot be listed.
    bool navigate(const std::string& dir);
    const std::string& dir() const { return dir_; }
    /// The folders, then the files passing the filter, each sorted by name.
    const std::vector<Entry>& entries() const { return entries_; }
    int filter() const { return filter_; }
    void set_filter(int i);
    /// The typed path's text (what Enter acts on).
    std::string typed() const { return typed_; }
    /// Where entry i was drawn in the last frame (window pixels; a zero
    /// height when it was scrolled out of view), for scripted tests.
    struct Rect {
        float x = 0, y = 0, w = 0, h = 0;
    };
    const std::vector<Rect>& entry_rects() const { return rects_; }
    /// The message shown under the list ("" when none): a folder that could not be read.
    const std::string& message() const { return message_; }

private:
    std::string accept_typed();
    void draw_places();
    std::string draw_list();

    bool open_ = false, opened_now_ = false, refocus_ = false;
    std::string dir_, message_;
    std::vector<Entry> entries_;
    std::vector<Place> places_;
    std::vector<Rect> rects_;
    int filter_ = 0, selected_ = -1;
    char typed_[2048] = "";
};

}  // namespace rosemotion::editor
