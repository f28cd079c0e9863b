// The subset of the LeapC C ABI the LeapC source uses, declared from the
// facts of docs/recording.md 4 (no Ultraleap header is copied or needed). Every
// struct is packed (the real headers wrap them in #pragma pack(1)); sizes and
// the offsets that matter are checked at compile time against the numbers
// docs/recording.md 4.3 gives for 64-bit builds.
//
// Layout families, told apart at run time by symbol presence:
//   v3 (3.2.x)   no LeapCloseConnection; LEAP_DIGIT 208, LEAP_HAND 1204,
//                LEAP_TRACKING_EVENT 72 (interaction box before nHands)
//   v4 .. v6     LeapCloseConnection present; LEAP_DIGIT 184, LEAP_HAND 1084,
//                LEAP_TRACKING_EVENT 48; LeapGetVersion from 5.2 on
#pragma once

#include <cstddef>
#include <cstdint>

namespace rosemotion::capture::leapc {

using eLeapRS = std::uint32_t;  // values exceed INT32_MAX
constexpr eLeapRS kSuccess = 0;
constexpr eLeapRS kTimeout = 0xE2010004;
constexpr eLeapRS kNotConnected = 0xE2010005;
constexpr eLeapRS kHandshakeIncomplete = 0xE2010006;
constexpr eLeapRS kNotAvailable = 0xE7010002;
inline bool failed(eLeapRS r) { return (r & 0x80000000u) != 0; }

enum EventType : std::uint32_t {
    kEventNone = 0,
    kEventConnection = 1,
    kEventConnectionLost = 2,
    kEventDevice = 3,
    kEventDeviceFailure = 4,
    kEventPolicy = 5,
    kEventTracking = 0x100,
    kEventLog = 0x103,
    kEventDeviceLost = 0x104,
    kEventDeviceStatusChange = 0x107,
    kEventDroppedFrame = 0x108,
};
constexpr std::uint64_t kPolicyBackgroundFrames = 0x1;
enum VersionPart : std::uint32_t { kClientLibrary = 0, kClientProtocol = 1, kServerLibrary = 2, kServerProtocol = 3 };
enum DevicePID : std::uint32_t {
    kPidPeripheral = 0x0003,
    kPidRigel = 0x1202,
    kPidSIR170 = 0x1203,
    kPid3Di = 0x1204,
    kPidLMC2 = 0x1206
};

using Connection = void*;  // LEAP_CONNECTION
using Device = void*;      // LEAP_DEVICE

#pragma pack(push, 1)
struct Vector {
    float x, y, z;
};
struct Quaternion {
    float x, y, z, w;
};
struct Bone {
    Vector prev_joint, next_joint;
    float width;
    Quaternion rotation;
};
struct Digit {  // v4+
    std::int32_t finger_id;
    Bone bones[4];  // metacarpal, proximal, intermediate, distal
    std::uint32_t is_extended;
};
struct DigitV3 {
    std::int32_t finger_id;
    Bone bones[4];
    Vector tip_velocity, stabilized_tip_position;
    std::uint32_t is_extended;
};
struct Palm {
    Vector position, stabilized_position, velocity, normal;
    float width;
    Vector direction;
    Quaternion orientation;
};
template <class D>
struct HandT {
    std::uint32_t id, flags, type;  // type: 0 left, 1 right
    float confidence;
    std::uint64_t visible_time;  // us
    float pinch_distance, grab_angle, pinch_strength, grab_strength;
    Palm palm;
    D digits[5];  // thumb, index, middle, ring, pinky
    Bone arm;     // prev = elbow, next = wrist
};
using Hand = HandT<Digit>;
using HandV3 = HandT<DigitV3>;
struct FrameHeader {
    void* reserved;
    std::int64_t frame_id;
    std::int64_t timestamp;  // us, LeapGetNow clock
};
struct TrackingEvent {  // v4+
    FrameHeader info;
    std::int64_t tracking_frame_id;
    std::uint32_t nHands;
    Hand* pHands;
    float framerate;
};
struct TrackingEventV3 {
    FrameHeader info;
    std::int64_t tracking_frame_id;
    Vector interaction_box_size, interaction_box_center;
    std::uint32_t nHands;
    HandV3* pHands;
    float framerate;
};
struct ConnectionConfig {
    std::uint32_t size, flags;
    const char* server_namespace;
};
struct ConnectionMessage {  // 16 bytes up to 4.0, 20 with device_id (4.1+)
    std::uint32_t size;
    std::uint32_t type;
    const void* pointer;
    std::uint32_t device_id;
};
struct DeviceRef {
    void* handle;
    std::uint32_t id;
};
struct DeviceEvent {
    std::uint32_t flags;
    DeviceRef device;
    std::uint32_t status;
};
struct DeviceInfo {
    std::uint32_t size, status, caps, pid, baseline, serial_length;
    char* serial;
    float h_fov, v_fov;
    std::uint32_t range;
};
struct ConnectionLostEvent {
    std::uint32_t flags;
};
struct Version {
    std::int32_t major, minor, patch;
};
#pragma pack(pop)

static_assert(sizeof(Vector) == 12 && sizeof(Quaternion) == 16, "LEAP_VECTOR / LEAP_QUATERNION");
static_assert(sizeof(Bone) == 44 && offsetof(Bone, rotation) == 28, "LEAP_BONE");
static_assert(sizeof(Digit) == 184 && offsetof(Digit, is_extended) == 180, "LEAP_DIGIT (v4+)");
static_assert(sizeof(DigitV3) == 208 && offsetof(DigitV3, is_extended) == 204, "LEAP_DIGIT (v3)");
static_assert(sizeof(Palm) == 80 && offsetof(Palm, direction) == 52 && offsetof(Palm, orientation) == 64, "LEAP_PALM");
static_assert(sizeof(Hand) == 1084 && offsetof(Hand, palm) == 40 && offsetof(Hand, digits) == 120 &&
                  offsetof(Hand, arm) == 1040 && offsetof(Hand, visible_time) == 16,
              "LEAP_HAND (v4+)");
static_assert(sizeof(HandV3) == 1204 && offsetof(HandV3, arm) == 1160, "LEAP_HAND (v3)");
static_assert(sizeof(FrameHeader) == 24, "LEAP_FRAME_HEADER");
static_assert(sizeof(TrackingEvent) == 48 && offsetof(TrackingEvent, nHands) == 32 &&
                  offsetof(TrackingEvent, pHands) == 36 && offsetof(TrackingEvent, framerate) == 44,
              "LEAP_TRACKING_EVENT (v4+): pHands at 36, unaligned");
static_assert(sizeof(TrackingEventV3) == 72 && offsetof(TrackingEventV3, nHands) == 56 &&
                  offsetof(TrackingEventV3, pHands) == 60 && offsetof(TrackingEventV3, framerate) == 68,
              "LEAP_TRACKING_EVENT (v3)");
static_assert(sizeof(ConnectionMessage) == 20 && offsetof(ConnectionMessage, pointer) == 8, "LEAP_CONNECTION_MESSAGE");
static_assert(sizeof(ConnectionConfig) == 16, "LEAP_CONNECTION_CONFIG (before 5.12)");
static_assert(sizeof(DeviceRef) == 12 && sizeof(DeviceEvent) == 20, "LEAP_DEVICE_REF / LEAP_DEVICE_EVENT");
static_assert(sizeof(DeviceInfo) == 44 && offsetof(DeviceInfo, serial) == 24, "LEAP_DEVICE_INFO");

// Function types (plain C calling convention on Linux).
extern "C" {
using FnGetNow = std::int64_t (*)();
using FnCreateConnection = eLeapRS (*)(const ConnectionConfig*, Connection*);
using FnOpenConnection = eLeapRS (*)(Connection);
using FnPollConnection = eLeapRS (*)(Connection, std::uint32_t timeout_ms, ConnectionMessage*);
using FnCloseConnection = void (*)(Connection);
using FnDestroyConnection = void (*)(Connection);
using FnSetPolicyFlags = eLeapRS (*)(Connection, std::uint64_t set, std::uint64_t clear);
using FnOpenDevice = eLeapRS (*)(DeviceRef, Device*);
using FnCloseDevice = void (*)(Device);
using FnGetDeviceInfo = eLeapRS (*)(Device, DeviceInfo*);
using FnGetVersion = eLeapRS (*)(Connection, VersionPart, Version*);
}

/// Name of a device PID as docs/recording.md 4.5 lists them.
inline const char* pid_name(std::uint32_t pid) {
    switch (pid) {
        case kPidPeripheral:
            return "Leap Motion Controller";
        case 0x1102:
            return "Dragonfly";
        case 0x1201:
            return "Nightcrawler";
        case kPidRigel:
            return "Rigel";
        case kPidSIR170:
            return "SIR170";
        case kPid3Di:
            return "3Di";
        case kPidLMC2:
            return "Leap Motion Controller 2";
        default:
            return "unknown device";
    }
}

}  // namespace rosemotion::capture::leapc
