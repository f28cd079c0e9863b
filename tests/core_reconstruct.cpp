// Bone bases rebuilt from joint positions (docs/skeleton.md 7) against the true
// bases of a real Leap v2 recording, for the right hand and a mirrored left.
#include <doctest/doctest.h>

#include "solve/reconstruct.hpp"
#include "test_util.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

using namespace rosemotion;
using json = nlohmann::json;

namespace {

// One hand of the recording: joint positions only (what reconstruction gets)
// plus the true bone bases from the file.
struct TrueHand {
    Hand hand;         // bases left at their defaults
    Mat3 truth[5][4];  // legacy convention, as recorded
};

Vec3 vec(const json& a) { return {a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>()}; }

int key_index(const json& keys, const std::string& name) {
    for (std::size_t i = 0; i < keys.size(); ++i)
        if (keys[i].is_string() && keys[i].get<std::string>() == name) return static_cast<int>(i);
    FAIL("key not in header row: ", name);
    return -1;
}

// formatVersion 2 (docs/recording.md 2.2): frames[0] is the key row, later frames
// are positional arrays in that order.
std::vector<TrueHand> load_pinch() {
    std::ifstream f(testutil::data("corpus/leap/pinch-57fps.json"));
    REQUIRE(f.good());
    const json doc = json::parse(f);
    REQUIRE(doc.at("metadata").at("formatVersion").get<int>() == 2);
    const json& frames = doc.at("frames");
    const json& header = frames.at(0);

    int hands_at = -1, pointables_at = -1;
    json hand_keys, pt_keys;
    for (std::size_t i = 0; i < header.size(); ++i) {
        if (!header[i].is_object()) continue;
        if (header[i].contains("hands")) {
            hands_at = static_cast<int>(i);
            hand_keys = header[i]["hands"].at(0);
        }
        if (header[i].contains("pointables")) {
            pointables_at = static_cast<int>(i);
            pt_keys = header[i]["pointables"].at(0);
        }
    }
    REQUIRE(hands_at >= 0);
    REQUIRE(pointables_at >= 0);
    const int h_id = key_index(hand_keys, "id"), h_type = key_index(hand_keys, "type"),
              h_dir = key_index(hand_keys, "direction"), h_normal = key_index(hand_keys, "palmNormal"),
              h_pos = key_index(hand_keys, "palmPosition");
    const int p_id = key_index(pt_keys, "id"), p_hand = key_index(pt_keys, "handId"),
              p_bases = key_index(pt_keys, "bases");
    const int p_joint[5] = {key_index(pt_keys, "carpPosition"), key_index(pt_keys, "mcpPosition"),
                            key_index(pt_keys, "pipPosition"), key_index(pt_keys, "dipPosition"),
                            key_index(pt_keys, "btipPosition")};

    std::vector<TrueHand> out;
    for (std::size_t fi = 1; fi < frames.size(); ++fi) {
        const json& fr = frames[fi];
        for (const json& h : fr.at(static_cast<std::size_t>(hands_at))) {
            TrueHand th;
            th.hand.id = h.at(static_cast<std::size_t>(h_id)).get<std::int64_t>();
            th.hand.type =
                h.at(static_cast<std::size_t>(h_type)).get<std::string>() == "left" ? HandType::Left : HandType::Right;
            th.hand.palm.direction = vec(h.at(static_cast<std::size_t>(h_dir)));
            th.hand.palm.normal = vec(h.at(static_cast<std::size_t>(h_normal)));
            th.hand.palm.position = vec(h.at(static_cast<std::size_t>(h_pos)));
            int seen = 0;
            for (const json& p : fr.at(static_cast<std::size_t>(pointables_at))) {
                if (p.at(static_cast<std::size_t>(p_hand)).get<std::int64_t>() != th.hand.id) continue;
                const int finger = static_cast<int>(p.at(static_cast<std::size_t>(p_id)).get<std::int64_t>() % 10);
                REQUIRE(finger >= 0);
                REQUIRE(finger < 5);
                seen |= 1 << finger;
                Digit& dg = th.hand.digits[finger];
                for (int b = 0; b < 4; ++b) {
                    dg.bones[b].prev_joint = vec(p.at(static_cast<std::size_t>(p_joint[b])));
                    dg.bones[b].next_joint = vec(p.at(static_cast<std::size_t>(p_joint[b + 1])));
                    // bases[b] = [xBasis, yBasis, zBasis]: rows of the nested array are the columns.
                    const json& rows = p.at(static_cast<std::size_t>(p_bases)).at(static_cast<std::size_t>(b));
                    th.truth[finger][b] = Mat3::from_columns(vec(rows.at(0)), vec(rows.at(1)), vec(rows.at(2)));
                }
            }
            REQUIRE(seen == 0x1F);
            out.push_back(th);
        }
    }
    return out;
}

const std::vector<TrueHand>& pinch() {
    static const std::vector<TrueHand> hands = load_pinch();
    return hands;
}

double angle_deg(Vec3 a, Vec3 b) { return std::atan2(norm(cross(a, b)), dot(a, b)) * kRadToDeg; }

// Whether the hinge axis of a finger is observable: the proximal and
// intermediate (or intermediate and distal) bones bent by 10 degrees or more.
bool bent(const Digit& dg) {
    auto u = [&](int b) { return normalized(dg.bones[b].next_joint - dg.bones[b].prev_joint); };
    return norm(cross(u(1), u(2))) >= 0.17 || norm(cross(u(2), u(3))) >= 0.17;
}

struct Stats {
    std::vector<double> v;
    double median() {
        if (v.empty()) return 0;
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
    }
    double pct(double q) {
        if (v.empty()) return 0;
        std::sort(v.begin(), v.end());
        return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
    }
    double max() const { return v.empty() ? 0 : *std::max_element(v.begin(), v.end()); }
};

Mat3 mirror_basis(const Mat3& b) {  // M * B with M = diag(-1, 1, 1)
    Mat3 r = b;
    for (int c = 0; c < 3; ++c) r.m[0][c] = -r.m[0][c];
    return r;
}
Vec3 mirror(Vec3 p) { return {-p.x, p.y, p.z}; }

Hand mirrored(const Hand& h) {
    Hand m = h;
    m.type = h.type == HandType::Right ? HandType::Left : HandType::Right;
    m.palm.normal = mirror(h.palm.normal);
    m.palm.direction = mirror(h.palm.direction);
    m.palm.position = mirror(h.palm.position);
    for (auto& dg : m.digits)
        for (auto& b : dg.bones) {
            b.prev_joint = mirror(b.prev_joint);
            b.next_joint = mirror(b.next_joint);
            b.basis = Mat3{};
        }
    return m;
}

Vec3 knuckle_line(const Hand& h) {  // index MCP -> pinky MCP
    return normalized(h.digits[static_cast<int>(Finger::Pinky)].bones[0].next_joint -
                      h.digits[static_cast<int>(Finger::Index)].bones[0].next_joint);
}

bool is_orthonormal(const Mat3& b, double tol) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (std::fabs(dot(b.col(i), b.col(j)) - (i == j ? 1.0 : 0.0)) > tol) return false;
    return true;
}

}  // namespace

TEST_CASE("reconstruct: hinge-axis bases match the true v2 bases of pinch-57fps") {
    const auto& hands = pinch();
    REQUIRE(hands.size() >= 100);
    Stats bent_x, all_x, straight_x, meta_x, z_err;
    int thumb_meta_checked = 0;
    for (const TrueHand& th : hands) {
        REQUIRE(th.hand.type == HandType::Right);
        Hand h = th.hand;
        reconstruct_bone_bases(h);
        for (int f = 0; f < 5; ++f) {
            const Digit& dg = h.digits[f];
            const bool is_bent = bent(th.hand.digits[f]);
            for (int b = 0; b < 4; ++b) {
                const Mat3& got = dg.bones[b].basis;
                const Mat3& want = th.truth[f][b];
                CHECK(determinant(got) == doctest::Approx(1.0).epsilon(1e-9));
                CHECK(is_orthonormal(got, 1e-9));
                if (f == 0 && b == 0) {  // zero-length thumb metacarpal: the proximal basis
                    CHECK(dg.bones[0].prev_joint == dg.bones[0].next_joint);
                    CHECK(got == dg.bones[1].basis);
                    ++thumb_meta_checked;
                    continue;
                }
                z_err.v.push_back(angle_deg(got.col(2), want.col(2)));
                const double ex = angle_deg(got.col(0), want.col(0));
                if (b == 0) {
                    meta_x.v.push_back(ex);
                    continue;
                }
                all_x.v.push_back(ex);
                (is_bent ? bent_x : straight_x).v.push_back(ex);
            }
        }
    }
    MESSAGE("x error, bent prox/int/dist bones (", bent_x.v.size(), "): median ", bent_x.median(), " deg, max ",
            bent_x.max(), " deg");
    MESSAGE("x error, straight fingers (", straight_x.v.size(), "): median ", straight_x.median(), " deg, 90% ",
            straight_x.pct(0.9), " deg, max ", straight_x.max(), " deg");
    MESSAGE("x error, all prox/int/dist (", all_x.v.size(), "): median ", all_x.median(), " deg, 90% ", all_x.pct(0.9),
            " deg, max ", all_x.max(), " deg");
    MESSAGE("x error, metacarpals by palm-x projection (", meta_x.v.size(), "): median ", meta_x.median(), " deg, 90% ",
            meta_x.pct(0.9), " deg, max ", meta_x.max(), " deg");
    MESSAGE("z error (", z_err.v.size(), " bones): median ", z_err.median(), " deg, max ", z_err.max(), " deg");
    CHECK(thumb_meta_checked == static_cast<int>(hands.size()));
    CHECK(bent_x.v.size() > 1000);
    CHECK(bent_x.median() < 0.05);
    CHECK(bent_x.max() < 1.0);
    // z is the bone direction: equal to the recorded one to float precision.
    CHECK(z_err.max() < 0.01);
}

TEST_CASE("reconstruct: a mirrored (left) hand gets the legacy left convention") {
    const auto& hands = pinch();
    int n_checked = 0, pinky_side_total = 0, pinky_side_ok = 0;
    Stats left_x;
    for (const TrueHand& th : hands) {
        Hand right = th.hand;
        reconstruct_bone_bases(right);
        Hand left = mirrored(th.hand);
        REQUIRE(left.type == HandType::Left);
        reconstruct_bone_bases(left);
        const Vec3 across_r = knuckle_line(right), across_l = knuckle_line(left);
        const bool is_bent[5] = {bent(th.hand.digits[0]), bent(th.hand.digits[1]), bent(th.hand.digits[2]),
                                 bent(th.hand.digits[3]), bent(th.hand.digits[4])};
        for (int f = 0; f < 5; ++f) {
            for (int b = 0; b < 4; ++b) {
                const Mat3& bl = left.digits[f].bones[b].basis;
                const Mat3& br = right.digits[f].bones[b].basis;
                CHECK(determinant(bl) == doctest::Approx(-1.0).epsilon(1e-9));
                // z still points from tip to base, y is still dorsal-ish for fingers.
                const Bone& bone = left.digits[f].bones[b];
                if (!(bone.prev_joint == bone.next_joint))
                    CHECK(dot(bl.col(2), normalized(bone.prev_joint - bone.next_joint)) ==
                          doctest::Approx(1.0).epsilon(1e-12));
                // Mirroring the result back gives the right-hand result.
                const Mat3 back = mirror_basis(bl);
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) CHECK(back.m[r][c] == doctest::Approx(br.m[r][c]).epsilon(1e-12));
                if (f > 0) {
                    // x toward the pinky side for both hands (fingers, not the rolled thumb).
                    pinky_side_total += 2;
                    pinky_side_ok += dot(bl.col(0), across_l) > 0;
                    pinky_side_ok += dot(br.col(0), across_r) > 0;
                }
                // Against the true bases mirrored to a left hand (B' = M B).
                if (b > 0 && is_bent[f]) left_x.v.push_back(angle_deg(bl.col(0), mirror_basis(th.truth[f][b]).col(0)));
                ++n_checked;
            }
        }
        // palm_basis: legacy hand basis, left-handed for the left hand, x to the pinky.
        const Mat3 pr = palm_basis(right), pl = palm_basis(left);
        CHECK(determinant(pr) == doctest::Approx(1.0).epsilon(1e-3));
        CHECK(determinant(pl) == doctest::Approx(-1.0).epsilon(1e-3));
        CHECK(dot(pr.col(0), across_r) > 0.5);
        CHECK(dot(pl.col(0), across_l) > 0.5);
        CHECK(pl.col(1) == -left.palm.normal);
        CHECK(pl.col(2) == -left.palm.direction);
    }
    MESSAGE("left hand: x error on bent bones median ", left_x.median(), " deg, max ", left_x.max(), " deg; ",
            pinky_side_ok, "/", pinky_side_total, " finger bone x axes toward the pinky");
    CHECK(n_checked == static_cast<int>(hands.size()) * 20);
    CHECK(pinky_side_ok == pinky_side_total);
    CHECK(left_x.median() < 0.05);
    CHECK(left_x.max() < 1.0);
}

TEST_CASE("reconstruct: palm_basis uses the raw normal and direction") {
    Hand h;
    h.type = HandType::Right;
    h.palm.normal = {0, -2, 0};  // deliberately not unit length
    h.palm.direction = {0, 0, -1};
    Mat3 b = palm_basis(h);
    CHECK(b.col(0) == cross(h.palm.normal, h.palm.direction));
    CHECK(b.col(1) == Vec3{0, 2, 0});
    CHECK(b.col(2) == Vec3{0, 0, 1});
    h.type = HandType::Left;
    b = palm_basis(h);
    CHECK(b.col(0) == -cross(h.palm.normal, h.palm.direction));
}

TEST_CASE("reconstruct: degenerate fingers give finite orthonormal bases") {
    Hand h;
    h.type = HandType::Right;
    h.palm.normal = {0, -1, 0};
    h.palm.direction = {0, 0, -1};
    for (int f = 0; f < 5; ++f) {
        Digit& dg = h.digits[f];
        const double x = 20.0 * f;
        for (int b = 0; b < 4; ++b) {  // straight finger along -z; finger 4 all zero-length
            const double len = f == 4 ? 0.0 : 30.0;
            dg.bones[b].prev_joint = {x, 0, -len * b};
            dg.bones[b].next_joint = {x, 0, -len * (b + 1)};
        }
    }
    h.digits[0].bones[0].next_joint = h.digits[0].bones[0].prev_joint;  // thumb metacarpal zero-length
    h.digits[1].bones[2].next_joint = h.digits[1].bones[2].prev_joint;  // zero-length intermediate
    h.digits[2].bones[0].next_joint = {40 + 30, 0, 0};                  // metacarpal along the palm x
    reconstruct_bone_bases(h);
    for (int f = 0; f < 5; ++f)
        for (int b = 0; b < 4; ++b) {
            const Mat3& m = h.digits[f].bones[b].basis;
            CAPTURE(f);
            CAPTURE(b);
            for (int r = 0; r < 3; ++r)
                for (int c = 0; c < 3; ++c) CHECK(std::isfinite(m.m[r][c]));
            CHECK(is_orthonormal(m, 1e-9));
        }
    // Straight finger: palm x projected, i.e. the palm basis itself here.
    const Mat3& mid = h.digits[3].bones[2].basis;
    CHECK(mid.col(0).x == doctest::Approx(1.0));
    CHECK(mid.col(1).y == doctest::Approx(1.0));
    CHECK(mid.col(2).z == doctest::Approx(1.0));
    CHECK(h.digits[0].bones[0].basis == h.digits[0].bones[1].basis);
    CHECK(h.digits[1].bones[2].basis == h.digits[1].bones[3].basis);
}
