// A synthetic hand for anyone without a sensor, and the ground truth of the
// solver tests: a procedural right (or mirrored left) hand performing
// scripted motions, whose exact joint angles are known.
//
// The rest pose is the AnyBody hand model's neutral posture (assets/
// anybody_neutral_horizontal.json): the directions of forearm, hand and
// every finger segment from its joint positions brought into Leap
// coordinates as docs/angles.md 4.3 does (P = K r0), with bone lengths and
// metacarpal-base positions measured on a real Leap recording (pinch-57fps:
// index 71/42/23/17 mm...). A motion gives every joint j a
// rotation L_j(t) relative to its parent; world orientations compose as
// G_j = G_parent L_j (G_root = I) and the Leap basis is B_j = G_j Rest_j.
// With the first frame at rest (every motion starts at zero), the
// first-frame reference of docs/angles.md 4.1 gives A_j = Rest_j, so
//     R_j = (A_j B_j^T)(A_p B_p^T)^T = G_j^T G_p = L_j^T,
// and the solver's angles are exactly the Cardan X-Y-Z angles of L_j. (The
// AnyBody neutral-zero reference cannot be exact: its C matrices are not
// orthogonal, e.g. the rows of C_elbow have norm 1.044, so no orthonormal
// Leap basis B gives A B^T orthogonal.)
#pragma once

#include "capture/frame_source.hpp"
#include "solve/solver.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>

namespace rosemotion::capture {

enum class SyntheticMotion { Mix, OpenToFist, FingerTaps, WristFlexion, Pronation, ThumbOpposition, Rest };
/// "mix", "fist" (open-to-fist), "taps", "wrist", "pronation", "thumb", "rest".
std::optional<SyntheticMotion> parse_synthetic_motion(const std::string& s);
const char* to_string(SyntheticMotion m);
const char* synthetic_motion_names();  ///< for help texts

/// Joint angles of every node (degrees, the X, Y, Z angles docs/angles.md 3
/// extracts; zero for the root and end sites).
using NodeAngles = std::array<Vec3, kHandNodes>;

class SyntheticHand {
public:
    explicit SyntheticHand(SyntheticMotion motion = SyntheticMotion::Mix, std::uint64_t seed = 1);
    /// Angles at time t (seconds from the start); all zero at t = 0.
    NodeAngles angles(double t_s) const;
    /// The right hand posed at those angles, moved dx_mm along x; a left hand
    /// is the mirror image of that (x -> -x), with the same angles.
    Hand hand(const NodeAngles& angles, HandType type, double dx_mm = 0) const;
    /// Length of one cycle of the motion, seconds.
    double period_s() const;
    SyntheticMotion motion() const { return motion_; }

private:
    SyntheticMotion motion_;
    std::uint64_t seed_;
    std::array<Mat3, kHandNodes> rest_;  // Rest_j (orthonormal)
    std::array<double, 5> amplitude_{};  // per motion part, from the seed
    std::array<double, kHandNodes> tremor_freq_{}, tremor_phase_{};
    Vec3 elbow_;  // fixed elbow position, mm
};

struct SyntheticOptions {
    SyntheticMotion motion = SyntheticMotion::Mix;
    double rate_hz = 120;
    HandType hand = HandType::Right;
    bool both_hands = false;
    bool realtime = true;  ///< paced by the clock; false: as fast as possible
    std::uint64_t seed = 1;
    std::int64_t frames = 0;  ///< 0: endless
};

/// Frame k has timestamp round(k * 1e6 / rate) us, id k + 1, and the hand(s)
/// at angles(timestamp * 1e-6).
class SyntheticSource : public FrameSource {
public:
    explicit SyntheticSource(SyntheticOptions options);
    std::string name() const override;
    std::string device() const override;
    double nominal_rate_hz() const override { return options_.rate_hz; }
    void open() override;
    PollStatus poll(Frame& out, int timeout_ms) override;

    const SyntheticHand& hand() const { return hand_; }
    /// The frame with index k (what poll() delivers k-th), without pacing.
    Frame frame(std::int64_t k) const;

private:
    SyntheticOptions options_;
    SyntheticHand hand_;
    std::int64_t next_ = 0;
    std::int64_t start_ns_ = 0;
};

}  // namespace rosemotion::capture
