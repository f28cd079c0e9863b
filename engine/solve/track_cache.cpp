// TrackCache (track_cache.hpp): the node rule, batch and incremental builds,
// and the HandTrack view.
#include "solve/track_cache.hpp"

#include "solve/reconstruct.hpp"

#include <algorithm>
#include <stdexcept>

namespace rosemotion {

namespace {

// The joint positions the node rule reads, from a Hand or straight from a
// stored record (the values decode_hand would give, without decoding the
// bases), so positions alone cost a few loads.
struct HandJoints {
    const Hand& h;
    bool has_arm() const { return h.has_arm; }
    Vec3 wrist() const { return h.arm.wrist; }
    Vec3 elbow() const { return h.arm.elbow; }
    Vec3 palm_direction() const { return h.palm.direction; }
    // Joint k of digit d: the prev joints of bones 0-3, then the tip.
    Vec3 joint(int d, int k) const { return k < 4 ? h.digits[d].bones[k].prev_joint : h.digits[d].bones[3].next_joint; }
};
struct RecordJoints {
    const TakeHandRecord& r;
    static Vec3 get(const float* v) { return {v[0], v[1], v[2]}; }
    bool has_arm() const { return (r.flags & 2) != 0; }
    Vec3 wrist() const { return get(r.wrist); }
    Vec3 elbow() const { return get(r.elbow); }
    Vec3 palm_direction() const { return get(r.palm_direction); }
    Vec3 joint(int d, int k) const { return get(r.digits[d].joints[k]); }
};

// The positions of the node rule (track_cache.hpp), mirrored for a left hand.
template <class Joints>
void node_positions(const Joints& j, bool left, Vec3* pos) {
    auto P = [&](Vec3 v) { return left ? mirror_x(v) : v; };
    Vec3 wrist, elbow;
    if (j.has_arm()) {
        wrist = P(j.wrist());
        elbow = P(j.elbow());
    } else {
        // docs/skeleton.md 6.1: carpal mean; the elbow is this row's own
        // estimate (HandTrack holds the first one).
        Vec3 sum;
        for (int f = 1; f < 5; ++f) sum += j.joint(f, 0);
        wrist = P(sum / 4.0);
        elbow = wrist - 250.0 * P(j.palm_direction());
    }
    pos[0] = {};
    pos[1] = elbow;
    pos[2] = wrist;
    for (int n = 3; n < kHandNodes; ++n) {
        const int s = hand_node_source(n);
        pos[n] = s <= -100 ? P(j.joint(-(s + 100), 4)) : P(j.joint(s / 4, s % 4));
    }
}

// The bases of the node rule from a packed record: what hand_nodes gives for
// decode_hand(r), bit for bit (the same quaternion decoding, the same palm
// basis from the same float32 normal and direction).
void record_node_bases(const TakeHandRecord& r, Mat3* bases) {
    const bool left = r.type == 0;
    auto B = [&](const Mat3& m) { return left ? mirror_x(m) : m; };
    auto Q = [&](const float q[4], int bit) {
        return B(quat_to_legacy_basis(q[0], q[1], q[2], q[3], (r.mirrored >> bit) & 1));
    };
    bases[0] = Mat3::identity();
    bases[1] = (r.flags & 2) != 0 ? Q(r.arm_rotation, 20) : Mat3::identity();
    const Vec3 n{r.palm_normal[0], r.palm_normal[1], r.palm_normal[2]};
    const Vec3 d{r.palm_direction[0], r.palm_direction[1], r.palm_direction[2]};
    bases[2] = B(palm_basis(n, d, left ? HandType::Left : HandType::Right));
    for (int node = 3; node < kHandNodes; ++node) {
        const int s = hand_node_source(node);
        bases[node] = s <= -100 ? Mat3::identity() : Q(r.digits[s / 4].rotations[s % 4], s);
    }
}

}  // namespace

void hand_nodes(const Hand& hand, Mat3* bases, Vec3* pos) {
    const bool left = hand.type == HandType::Left;
    auto B = [&](const Mat3& m) { return left ? mirror_x(m) : m; };
    node_positions(HandJoints{hand}, left, pos);
    bases[0] = Mat3::identity();
    bases[1] = hand.has_arm ? B(hand.arm.basis) : Mat3::identity();
    bases[2] = B(palm_basis(hand));
    for (int n = 3; n < kHandNodes; ++n) {
        const int s = hand_node_source(n);
        bases[n] = s <= -100 ? Mat3::identity() : B(hand.digits[s / 4].bones[s % 4].basis);
    }
}

void hand_node_positions(const FrameStore& store, int f, int h, Vec3* positions) {
    const bool left = store.hand_type(f, h) == HandType::Left;
    if (const TakeHandRecord* r = store.record(f, h)) {
        node_positions(RecordJoints{*r}, left, positions);
    } else if (const Hand* stored = store.stored_hand(f, h)) {
        node_positions(HandJoints{*stored}, left, positions);
    } else {  // a Derived store: its hand with the joints set
        const Hand hand = store.hand_joints(f, h);
        node_positions(HandJoints{hand}, left, positions);
    }
}

// ---- the cache ------------------------------------------------------------------

std::shared_ptr<TrackCache> TrackCache::create(std::string source, double declared_frame_rate) {
    auto c = std::make_shared<TrackCache>(Private{});
    c->source_ = std::move(source);
    c->declared_frame_rate_ = declared_frame_rate;
    return c;
}

void TrackCache::reserve(std::size_t frames) {
    timestamps_us_.reserve(frames);
    for (Side& s : sides_) s.row_of_frame.reserve(frames);
}

namespace {

// Live pushes grow the arrays in large steps (a minute at 120 Hz first, then
// doubling), reserved before they are touched: such blocks are huge-page
// mappings (util/huge_alloc.hpp), so a push rarely faults and the arrays move
// once per doubling instead of std::vector's growth from a handful of rows.
constexpr std::size_t kFirstRows = 7200;

template <class V>
void reserve_for_one_more(V& v, std::size_t per_row) {
    if (v.size() + per_row > v.capacity()) v.reserve(std::max(2 * v.capacity(), kFirstRows * per_row));
}

}  // namespace

void TrackCache::reserve_rows(const std::size_t rows[2]) {
    for (std::size_t i = 0; i < 2; ++i) {
        sides_[i].source_frame.reserve(rows[i]);
        sides_[i].has_arm.reserve(rows[i]);
        sides_[i].bases.reserve(rows[i] * kHandNodes);
        sides_[i].positions.reserve(rows[i] * kHandNodes);
    }
}

void TrackCache::add_row(HandType side, const Hand& hand) {
    Side& s = sides_[index(side)];
    reserve_for_one_more(s.source_frame, 1);
    reserve_for_one_more(s.has_arm, 1);
    reserve_for_one_more(s.bases, kHandNodes);
    reserve_for_one_more(s.positions, kHandNodes);
    s.row_of_frame.back() = static_cast<int>(s.source_frame.size());
    s.source_frame.push_back(frames() - 1);
    s.has_arm.push_back(hand.has_arm ? 1 : 0);
    const std::size_t at = s.bases.size();
    s.bases.resize(at + kHandNodes);
    s.positions.resize(at + kHandNodes);
    hand_nodes(hand, s.bases.data() + at, s.positions.data() + at);
}

void TrackCache::push(const Frame& frame) {
    if (store_) throw std::logic_error("TrackCache::push: a cache referencing a store takes no pushes");
    reserve_for_one_more(timestamps_us_, 1);
    for (Side& s : sides_) reserve_for_one_more(s.row_of_frame, 1);
    timestamps_us_.push_back(frame.timestamp_us);
    for (Side& s : sides_) s.row_of_frame.push_back(-1);
    for (HandType side : {HandType::Left, HandType::Right})
        for (const Hand& h : frame.hands)
            if (h.type == side && h.has_fingers) {
                add_row(side, h);
                // A live stream without carpal positions (docs/skeleton.md 6.2).
                carpals_estimated = carpals_estimated || h.carpals_estimated;
                break;
            }
}

void TrackCache::push(const FrameStore& store, int f) {
    if (store_) throw std::logic_error("TrackCache::push: a cache referencing a store takes no pushes");
    if (f != frames()) throw std::invalid_argument("TrackCache::push: frames must be pushed in order");
    reserve_for_one_more(timestamps_us_, 1);
    for (Side& s : sides_) reserve_for_one_more(s.row_of_frame, 1);
    timestamps_us_.push_back(store.timestamp_us(f));
    for (Side& s : sides_) s.row_of_frame.push_back(-1);
    for (HandType side : {HandType::Left, HandType::Right}) {
        int h = store.find_hand(f, side);
        if (h >= 0) add_row(side, store.hand(f, h));
    }
}

std::shared_ptr<TrackCache> TrackCache::build(std::shared_ptr<const FrameStore> store) {
    auto c = create(store->info().source, store->info().declared_frame_rate);
    c->carpals_estimated = store->info().carpals_estimated;
    const int frames = store->frames();
    c->reserve(static_cast<std::size_t>(frames));
    // Rows per side known up front: one allocation per array.
    std::size_t rows[2] = {0, 0};
    for (int f = 0; f < frames; ++f)
        for (HandType side : {HandType::Left, HandType::Right}) rows[index(side)] += store->has_hand(f, side);
    if (store->precision() == FrameStore::Precision::Double) {
        c->reserve_rows(rows);
        for (int f = 0; f < frames; ++f) c->push(*store, f);
        return c;
    }
    // Referenced form (Float and Derived stores): a row is its frame and hand
    // index; nothing decoded.
    for (std::size_t i = 0; i < 2; ++i) {
        c->sides_[i].source_frame.reserve(rows[i]);
        c->sides_[i].has_arm.reserve(rows[i]);
        c->sides_[i].hand.reserve(rows[i]);
    }
    for (int f = 0; f < frames; ++f) {
        c->timestamps_us_.push_back(store->timestamp_us(f));
        for (HandType side : {HandType::Left, HandType::Right}) {
            Side& s = c->sides_[index(side)];
            const int h = store->find_hand(f, side);
            s.row_of_frame.push_back(h < 0 ? -1 : static_cast<int>(s.source_frame.size()));
            if (h < 0) continue;
            s.source_frame.push_back(f);
            s.has_arm.push_back(store->hand_has_arm(f, h) ? 1 : 0);
            s.hand.push_back(static_cast<std::uint8_t>(h));
        }
    }
    c->store_ = std::move(store);
    return c;
}

std::shared_ptr<TrackCache> TrackCache::build(const Take& take) {
    auto c = create(take.info.source, take.info.declared_frame_rate);
    c->carpals_estimated = take.info.carpals_estimated;
    c->reserve(take.frames.size());
    std::size_t rows[2] = {0, 0};
    for (const Frame& f : take.frames)
        for (HandType side : {HandType::Left, HandType::Right})
            rows[index(side)] += std::any_of(f.hands.begin(), f.hands.end(),
                                             [&](const Hand& h) { return h.type == side && h.has_fingers; });
    c->reserve_rows(rows);
    for (const Frame& f : take.frames) c->push(f);
    return c;
}

void TrackCache::node_bases(HandType side, int row, Mat3* out) const {
    const Side& s = sides_[index(side)];
    const auto r = static_cast<std::size_t>(row);
    if (store_) {
        if (const TakeHandRecord* rec = store_->record(s.source_frame[r], s.hand[r])) {
            record_node_bases(*rec, out);
        } else {  // a Derived store: the node rule on its materialised hand
            Vec3 positions[kHandNodes];
            hand_nodes(store_->hand(s.source_frame[r], s.hand[r]), out, positions);
        }
        return;
    }
    std::copy_n(s.bases.data() + r * kHandNodes, kHandNodes, out);
}

void TrackCache::node_positions(HandType side, int row, Vec3* out) const {
    const Side& s = sides_[index(side)];
    const auto r = static_cast<std::size_t>(row);
    if (store_) {
        hand_node_positions(*store_, s.source_frame[r], s.hand[r], out);
        return;
    }
    std::copy_n(s.positions.data() + r * kHandNodes, kHandNodes, out);
}

std::array<Mat3, kHandNodes> TrackCache::bases(HandType side, int row) const {
    std::array<Mat3, kHandNodes> out;
    node_bases(side, row, out.data());
    return out;
}

std::array<Vec3, kHandNodes> TrackCache::positions(HandType side, int row) const {
    std::array<Vec3, kHandNodes> out;
    node_positions(side, row, out.data());
    return out;
}

Vec3 TrackCache::elbow(HandType side, int row) const {
    if (store_) return positions(side, row)[1];
    return sides_[index(side)].positions[static_cast<std::size_t>(row) * kHandNodes + 1];
}

std::array<Vec3, kHandNodes> TrackCache::world_positions(HandType side, int row, int hold_row) const {
    std::array<Vec3, kHandNodes> out = positions(side, row);
    if (!has_arm(side, row)) out[1] = elbow(side, hold_row);
    if (side == HandType::Left)
        for (auto& v : out) v = mirror_x(v);
    return out;
}

std::size_t TrackCache::memory_bytes() const {
    std::size_t n = timestamps_us_.capacity() * sizeof(std::int64_t);
    for (const Side& s : sides_)
        n += (s.row_of_frame.capacity() + s.source_frame.capacity()) * sizeof(int) + s.has_arm.capacity() +
             s.hand.capacity() + s.bases.capacity() * sizeof(Mat3) + s.positions.capacity() * sizeof(Vec3);
    return n;
}

// ---- the view --------------------------------------------------------------------

void TrackBases::copy(std::size_t f, Mat3* out) const { rows_->cache->node_bases(rows_->side, rows_->rows[f], out); }

std::array<Mat3, kHandNodes> TrackBases::operator[](std::size_t f) const {
    return rows_->cache->bases(rows_->side, rows_->rows[f]);
}

std::array<Mat3, kHandNodes> TrackBases::anchor() const { return rows_->cache->bases(rows_->side, rows_->anchor_row); }

std::array<Vec3, kHandNodes> TrackPositions::operator[](std::size_t f) const {
    const HandTrackRows& r = *rows_;
    std::array<Vec3, kHandNodes> out = r.cache->positions(r.side, r.rows[f]);
    if (!r.cache->has_arm(r.side, r.rows[f])) {
        if (r.arm_from.empty()) {
            out[1] = r.held_elbow;
        } else {  // the last tracked forearm, from this frame's wrist
            const auto q = r.cache->positions(r.side, r.arm_from[f]);
            out[1] = out[2] + (q[1] - q[2]);
        }
    }
    return out;
}

std::array<Vec3, kHandNodes> TrackPositions::anchor() const {
    return rows_->cache->positions(rows_->side, rows_->anchor_row);
}

HandTrack make_hand_track(std::shared_ptr<const TrackCache> cache, HandType side, std::vector<int> rows,
                          int anchor_row) {
    HandTrack t;
    t.side = side;
    t.carpals_estimated = cache->carpals_estimated;
    t.timestamps_us.reserve(rows.size());
    t.source_frames.reserve(rows.size());
    for (int row : rows) {
        int f = cache->source_frame(side, row);
        t.source_frames.push_back(f);
        t.timestamps_us.push_back(cache->timestamp_us(f));
        t.arm_estimated = t.arm_estimated || !cache->has_arm(side, row);
    }
    auto r = std::make_shared<HandTrackRows>();
    if (anchor_row < 0 && !rows.empty()) anchor_row = rows.front();
    r->anchor_row = anchor_row;
    // docs/skeleton.md 6.1: the elbow estimated at the first accepted frame
    // is held; after a first frame with arm data, an arm-less frame keeps the
    // last tracked forearm vector.
    if (anchor_row >= 0 && !cache->has_arm(side, anchor_row)) {
        r->held_elbow = cache->elbow(side, anchor_row);
    } else if (anchor_row >= 0 && t.arm_estimated) {
        r->arm_from.resize(rows.size());
        int last = anchor_row;
        for (std::size_t f = 0; f < rows.size(); ++f) {
            if (cache->has_arm(side, rows[f])) last = rows[f];
            r->arm_from[f] = last;
        }
    }
    r->cache = std::move(cache);
    r->side = side;
    r->rows = std::move(rows);
    t.bases.rows_ = r;
    t.positions.rows_ = r;
    return t;
}

}  // namespace rosemotion
