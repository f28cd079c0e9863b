#include "edit/session.hpp"

#include <nlohmann/json.hpp>

#include <chrono>

namespace rosemotion {

EditSession::EditSession(std::shared_ptr<const FrameTimeline> source, SessionOptions options)
    : EditSession(source, initial_edit_state(source ? source->frame_count() : 0), std::move(options)) {}

EditSession::EditSession(std::shared_ptr<const FrameTimeline> source, EditState base, SessionOptions options)
    : source_(std::move(source)),
      options_(std::move(options)),
      base_(std::move(base)),
      state_(base_),
      history_(options_.history_budget_bytes) {
    if (!source_) throw EditError("an edit session needs a source");
}

double EditSession::now() const {
    if (options_.clock) return options_.clock();
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool EditSession::should_merge(const Command& c, double t) const {
    if (!mergeable_ || !history_.can_undo()) return false;
    std::string key = c.merge_key();
    if (key.empty()) return false;
    const Command& top = history_.done(history_.done_count() - 1);
    if (top.merge_key() != key) return false;
    return gesture_ || t - last_time_ <= options_.merge_window_s;
}

void EditSession::write_journal(const std::string& line) {
    if (journal_) journal_->append(line);
}

void EditSession::record(std::unique_ptr<Command> command, bool merge) {
    auto dropped = merge ? history_.merged_into_top(*command) : history_.push(std::move(command));
    // The state before the new oldest step: fold the dropped steps into the base.
    for (auto& d : dropped) d->apply(base_, *source_);
    modified_ = true;
}

const std::string& EditSession::execute(std::unique_ptr<Command> command) {
    double t = now();
    bool merge = should_merge(*command, t);
    command->apply(state_, *source_);  // throws EditError with the state unchanged
    if (journal_) {
        nlohmann::json j = command->to_json();
        if (merge) j["merge"] = true;
        try {
            write_journal(j.dump());
        } catch (...) {
            command->revert(state_);
            throw;
        }
    }
    record(std::move(command), merge);
    last_time_ = t;
    mergeable_ = true;
    return history_.done(history_.done_count() - 1).label();
}

int EditSession::add_marker(int position, std::string label) {
    int id = state_.next_marker_id;
    execute(make_add_marker(state_.current, position, std::move(label)));
    return id;
}

void EditSession::begin_gesture() {
    gesture_ = true;
    mergeable_ = false;  // the gesture's first command starts a new step
}

void EditSession::end_gesture() {
    gesture_ = false;
    mergeable_ = false;
}

void EditSession::undo(int count) {
    if (count < 1 || count > history_.done_count())
        throw EditError("cannot undo " + std::to_string(count) + " steps (" + std::to_string(history_.done_count()) +
                        " to undo)");
    write_journal(nlohmann::json{{"op", "undo"}, {"count", count}}.dump());
    replay_undo(count);
}

void EditSession::redo(int count) {
    if (count < 1 || count > history_.undone_count())
        throw EditError("cannot redo " + std::to_string(count) + " steps (" + std::to_string(history_.undone_count()) +
                        " to redo)");
    write_journal(nlohmann::json{{"op", "redo"}, {"count", count}}.dump());
    replay_redo(count);
}

void EditSession::go_to(int done) {
    int n = history_.done_count();
    if (done < 0 || done > n + history_.undone_count())
        throw EditError("history step " + std::to_string(done) + " does not exist");
    if (done < n) undo(n - done);
    if (done > n) redo(done - n);
}

void EditSession::replay(std::unique_ptr<Command> command, bool merge) {
    if (merge) {
        if (!history_.can_undo() || command->merge_key().empty() ||
            history_.done(history_.done_count() - 1).merge_key() != command->merge_key())
            throw EditError("a merged command does not continue the previous step");
    }
    command->apply(state_, *source_);
    record(std::move(command), merge);
    mergeable_ = false;
}

void EditSession::replay_undo(int count) {
    if (count < 1 || count > history_.done_count())
        throw EditError("cannot undo " + std::to_string(count) + " steps (" + std::to_string(history_.done_count()) +
                        " to undo)");
    for (int i = 0; i < count; ++i) history_.pop_for_undo().revert(state_);
    mergeable_ = false;
    modified_ = true;
}

void EditSession::replay_redo(int count) {
    if (count < 1 || count > history_.undone_count())
        throw EditError("cannot redo " + std::to_string(count) + " steps (" + std::to_string(history_.undone_count()) +
                        " to redo)");
    for (int i = 0; i < count; ++i) {
        Command& c = history_.pop_for_redo();
        try {
            c.apply(state_, *source_);  // the state it was first applied to: cannot fail
        } catch (...) {
            history_.unpop_redo();
            throw;
        }
        history_.recount_top();
    }
    mergeable_ = false;
    modified_ = true;
}

}  // namespace rosemotion
