// A stand-in libLeapC for the capture tests: the same C ABI as Ultraleap's
// library (docs/recording.md 4; declarations in engine/capture/leapc_abi.hpp,
// whose sizes and offsets are checked against that page), serving the frames
// of a recording instead of a sensor. Built three times: STUB_LEAPC_MAJOR 3
// (3.x layout: no LeapCloseConnection, larger digit/hand/tracking structs),
// 4 (no LeapGetVersion) and 5 (everything).
//
// Like the real service it first sends a Connection event, then a Device
// event, and streams tracking events only once BackgroundFrames is set (an
// unfocused client gets nothing otherwise). Environment:
//   ROSEMOTION_LEAPC_STUB_RECORDING   the recording or take to serve
//   ROSEMOTION_LEAPC_STUB_RESTART_AFTER=N   after N frames the "service
//                                      restarts": ConnectionLost, a few polls
//                                      of NotConnected, then Connection again
//   ROSEMOTION_LEAPC_STUB_NO_SERVICE=1 never connects
#include "leapc_abi.hpp"

#include "formats/take/take_file.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

using namespace rosemotion;
namespace L = rosemotion::capture::leapc;

#if STUB_LEAPC_MAJOR == 3
using StubHand = L::HandV3;
using StubEvent = L::TrackingEventV3;
#else
using StubHand = L::Hand;
using StubEvent = L::TrackingEvent;
#endif

namespace {

struct Conn {
    std::vector<Frame> frames;
    std::size_t next = 0;
    int phase = 0;  // 0 send Connection, 1 send Device, 2 stream
    bool background = false;
    std::size_t restart_after = 0;
    bool restarted = false;
    int down_polls = 0;
    bool no_service = false;
    // Storage the last message points into (valid until the next poll).
    L::DeviceEvent device_event{};
    L::ConnectionLostEvent lost{};
    std::uint32_t connection_flags = 0;
    StubEvent tracking{};
    std::vector<StubHand> hands;
};

L::Vector v(Vec3 p) { return {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)}; }

// Legacy basis -> LeapC's proper rotation (left hands: x negated back).
L::Quaternion q(Mat3 b, bool left) {
    if (left)
        for (int r = 0; r < 3; ++r) b.m[r][0] = -b.m[r][0];
    double d[4];
    basis_to_quat(b, d);
    return {static_cast<float>(d[0]), static_cast<float>(d[1]), static_cast<float>(d[2]), static_cast<float>(d[3])};
}

L::Bone bone(const Vec3& prev, const Vec3& next, double width, const Mat3& basis, bool left) {
    return {v(prev), v(next), static_cast<float>(width), q(basis, left)};
}

StubHand to_leapc(const Hand& h) {
    StubHand o;
    std::memset(&o, 0, sizeof o);
    const bool left = h.type == HandType::Left;
    o.id = static_cast<std::uint32_t>(h.id);
    o.type = left ? 0 : 1;
    o.confidence = static_cast<float>(h.confidence);
    o.pinch_strength = static_cast<float>(h.pinch_strength);
    o.grab_strength = static_cast<float>(h.grab_strength);
    o.palm.position = v(h.palm.position);
    o.palm.stabilized_position = v(h.palm.stabilized_position);
    o.palm.velocity = v(h.palm.velocity);
    o.palm.normal = v(h.palm.normal);
    o.palm.direction = v(h.palm.direction);
    o.palm.width = static_cast<float>(h.palm.width_mm);
    for (int f = 0; f < 5; ++f) {
        o.digits[f].finger_id = f;
        for (int b = 0; b < 4; ++b) {
            const Bone& src = h.digits[f].bones[b];
            o.digits[f].bones[b] = bone(src.prev_joint, src.next_joint, src.width_mm, src.basis, left);
        }
        o.digits[f].is_extended = h.digits[f].extended ? 1 : 0;
    }
    o.arm = bone(h.arm.elbow, h.arm.wrist, h.arm.width_mm, h.arm.basis, left);
    return o;
}

void nap(std::uint32_t timeout_ms) {
    std::this_thread::sleep_for(std::chrono::milliseconds(std::min<std::uint32_t>(timeout_ms, 20)));
}

}  // namespace

#define STUB_EXPORT extern "C" __attribute__((visibility("default")))

STUB_EXPORT std::int64_t LeapGetNow() {
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

STUB_EXPORT L::eLeapRS LeapCreateConnection(const L::ConnectionConfig*, L::Connection* out) {
    if (!out) return 0xE2010001;  // InvalidArgument
    auto* c = new Conn;
    if (const char* p = std::getenv("ROSEMOTION_LEAPC_STUB_RECORDING"); p && *p) {
        try {
            c->frames = read_take_or_recording(p).frames;
        } catch (...) {
            delete c;
            return 0xE2010000;  // UnknownError
        }
    }
    if (const char* n = std::getenv("ROSEMOTION_LEAPC_STUB_RESTART_AFTER"))
        c->restart_after = std::strtoul(n, nullptr, 10);
    if (const char* n = std::getenv("ROSEMOTION_LEAPC_STUB_NO_SERVICE")) c->no_service = std::string(n) == "1";
    *out = c;
    return L::kSuccess;
}

STUB_EXPORT L::eLeapRS LeapOpenConnection(L::Connection) { return L::kSuccess; }

STUB_EXPORT L::eLeapRS LeapSetPolicyFlags(L::Connection conn, std::uint64_t set, std::uint64_t clear) {
    auto* c = static_cast<Conn*>(conn);
    if (set & L::kPolicyBackgroundFrames) c->background = true;
    if (clear & L::kPolicyBackgroundFrames) c->background = false;
    return L::kSuccess;
}

STUB_EXPORT L::eLeapRS LeapPollConnection(L::Connection conn, std::uint32_t timeout_ms, L::ConnectionMessage* msg) {
    auto* c = static_cast<Conn*>(conn);
    if (!c || !msg) return 0xE2010001;
    // Fill only the fields this layout has (16 bytes before 4.1).
    std::memset(msg, 0, STUB_LEAPC_MAJOR >= 5 ? sizeof(L::ConnectionMessage) : 16);
    msg->size = STUB_LEAPC_MAJOR >= 5 ? sizeof(L::ConnectionMessage) : 16;
    if (c->no_service) {
        nap(timeout_ms);
        return L::kTimeout;
    }
    if (c->down_polls > 0) {  // the service is restarting
        --c->down_polls;
        nap(timeout_ms);
        if (c->down_polls == 0) c->phase = 0;
        return L::kNotConnected;
    }
    if (c->phase == 0) {
        c->phase = 1;
        msg->type = L::kEventConnection;
        msg->pointer = &c->connection_flags;
        return L::kSuccess;
    }
    if (c->phase == 1) {
        c->phase = 2;
        c->device_event = {};
        c->device_event.device.handle = reinterpret_cast<void*>(0x1);
        c->device_event.device.id = 1;
        c->device_event.status = 0x1;  // streaming
        msg->type = L::kEventDevice;
        msg->pointer = &c->device_event;
        return L::kSuccess;
    }
    if (!c->background) {  // no frames for a client that did not ask for them
        nap(timeout_ms);
        return L::kTimeout;
    }
    if (c->restart_after > 0 && c->next == c->restart_after && !c->restarted) {
        c->restarted = true;
        c->down_polls = 5;
        c->background = false;  // a new service knows nothing of our policy
        msg->type = L::kEventConnectionLost;
        msg->pointer = &c->lost;
        return L::kSuccess;
    }
    if (c->next >= c->frames.size()) {
        nap(timeout_ms);
        return L::kTimeout;
    }
    const Frame& f = c->frames[c->next++];
    c->hands.clear();
    for (const Hand& h : f.hands) c->hands.push_back(to_leapc(h));
    std::memset(&c->tracking, 0, sizeof c->tracking);
    c->tracking.info.frame_id = f.id;
    c->tracking.info.timestamp = f.timestamp_us;
    c->tracking.tracking_frame_id = f.id;
    c->tracking.nHands = static_cast<std::uint32_t>(c->hands.size());
    c->tracking.pHands = c->hands.empty() ? nullptr : c->hands.data();
    c->tracking.framerate = static_cast<float>(f.frame_rate);
    msg->type = L::kEventTracking;
    msg->pointer = &c->tracking;
    return L::kSuccess;
}

STUB_EXPORT L::eLeapRS LeapOpenDevice(L::DeviceRef ref, L::Device* out) {
    if (!out || ref.id != 1) return 0xE2010001;
    *out = reinterpret_cast<void*>(0x2);
    return L::kSuccess;
}

STUB_EXPORT L::eLeapRS LeapGetDeviceInfo(L::Device dev, L::DeviceInfo* info) {
    static const char serial[] = "STUB-0042";
    if (dev != reinterpret_cast<void*>(0x2) || !info) return 0xE2010001;
    info->status = 0x1;
    info->pid = L::kPidLMC2;
    info->baseline = 40000;
    info->h_fov = 2.6f;
    info->v_fov = 2.3f;
    info->range = 1100000;
    if (!info->serial || info->serial_length < sizeof serial) {
        info->serial_length = sizeof serial;
        return 0xE2010003;  // InsufficientBuffer
    }
    std::memcpy(info->serial, serial, sizeof serial);
    return L::kSuccess;
}

STUB_EXPORT void LeapCloseDevice(L::Device) {}

#if STUB_LEAPC_MAJOR >= 4
STUB_EXPORT void LeapCloseConnection(L::Connection) {}
#endif

STUB_EXPORT void LeapDestroyConnection(L::Connection conn) { delete static_cast<Conn*>(conn); }

#if STUB_LEAPC_MAJOR >= 5
STUB_EXPORT L::eLeapRS LeapGetVersion(L::Connection, L::VersionPart part, L::Version* out) {
    if (!out) return 0xE2010001;
    *out = part == L::kServerLibrary ? L::Version{5, 13, 2} : L::Version{5, 13, 1};
    return L::kSuccess;
}
#endif
