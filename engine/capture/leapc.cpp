// The LeapC source (leapc.hpp): dlopen, layout by symbol presence, the poll
// loop of docs/recording.md 4.4 (connection, policy, device and tracking events,
// reconnection when the service restarts), LEAP_HAND -> legacy Hand.
#include "capture/leapc.hpp"

#include "leapc_abi.hpp"

#include "capture/capture.hpp"

#include <dlfcn.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

namespace rosemotion::capture {

namespace {

namespace fs = std::filesystem;

std::vector<std::string> candidates(const std::string& explicit_path) {
    std::vector<std::string> c;
    auto add_dir = [&](const std::string& d) {
        c.push_back(d + "/libLeapC.so");
        c.push_back(d + "/libLeapC.so.5");
    };
    auto add = [&](const std::string& p) {
        std::error_code ec;
        if (fs::is_directory(p, ec))
            add_dir(p);
        else
            c.push_back(p);
    };
    if (!explicit_path.empty()) {
        add(explicit_path);
        return c;  // an explicit choice is not second-guessed
    }
    if (const char* e = std::getenv("LEAPC_LIBRARY"); e && *e) add(e);
    if (const char* e = std::getenv("LEAPSDK_INSTALL_LOCATION"); e && *e) {
        add_dir(std::string(e) + "/lib");
        add_dir(std::string(e) + "/lib/x64");
    }
    add_dir("/usr/lib/ultraleap-hand-tracking-service");
    add_dir("/opt/ultraleap/LeapSDK/lib");
    c.push_back("libLeapC.so.5");  // the dynamic linker's own search
    c.push_back("libLeapC.so");
    return c;
}

struct Library {
    void* handle = nullptr;
    std::string path, layout;
    bool v3 = false;
    leapc::FnGetNow get_now = nullptr;
    leapc::FnCreateConnection create = nullptr;
    leapc::FnOpenConnection open = nullptr;
    leapc::FnPollConnection poll = nullptr;
    leapc::FnCloseConnection close = nullptr;  // absent in 3.x
    leapc::FnDestroyConnection destroy = nullptr;
    leapc::FnSetPolicyFlags set_policy = nullptr;
    leapc::FnOpenDevice open_device = nullptr;
    leapc::FnCloseDevice close_device = nullptr;
    leapc::FnGetDeviceInfo device_info = nullptr;
    leapc::FnGetVersion get_version = nullptr;  // 5.2+

    ~Library() {
        if (handle) dlclose(handle);
    }

    // Loads the first candidate that has the required symbols.
    bool load(const std::string& explicit_path, LeapCLibraryInfo& info) {
        info.searched = candidates(explicit_path);
        std::string errors;
        for (const std::string& p : info.searched) {
            void* h = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!h) {
                const char* e = dlerror();
                std::error_code ec;
                if (p.find('/') == std::string::npos || fs::exists(p, ec))
                    errors += std::string("\n  ") + (e ? e : p.c_str());
                continue;
            }
            auto sym = [&](const char* name) { return dlsym(h, name); };
            create = reinterpret_cast<leapc::FnCreateConnection>(sym("LeapCreateConnection"));
            open = reinterpret_cast<leapc::FnOpenConnection>(sym("LeapOpenConnection"));
            poll = reinterpret_cast<leapc::FnPollConnection>(sym("LeapPollConnection"));
            destroy = reinterpret_cast<leapc::FnDestroyConnection>(sym("LeapDestroyConnection"));
            if (!create || !open || !poll || !destroy) {
                errors += "\n  " + p + ": not a LeapC library (LeapCreateConnection/LeapPollConnection missing)";
                dlclose(h);
                continue;
            }
            handle = h;
            close = reinterpret_cast<leapc::FnCloseConnection>(sym("LeapCloseConnection"));
            get_now = reinterpret_cast<leapc::FnGetNow>(sym("LeapGetNow"));
            set_policy = reinterpret_cast<leapc::FnSetPolicyFlags>(sym("LeapSetPolicyFlags"));
            open_device = reinterpret_cast<leapc::FnOpenDevice>(sym("LeapOpenDevice"));
            close_device = reinterpret_cast<leapc::FnCloseDevice>(sym("LeapCloseDevice"));
            device_info = reinterpret_cast<leapc::FnGetDeviceInfo>(sym("LeapGetDeviceInfo"));
            get_version = reinterpret_cast<leapc::FnGetVersion>(sym("LeapGetVersion"));
            v3 = close == nullptr;
            layout = v3 ? "3.x" : get_version ? "5.2+" : "4.x-5.1";
            Dl_info dl{};
            path = dladdr(reinterpret_cast<void*>(create), &dl) && dl.dli_fname ? dl.dli_fname : p;
            info.found = true;
            info.path = path;
            info.layout = layout;
            return true;
        }
        info.error = "no LeapC library found (tried: ";
        for (std::size_t i = 0; i < info.searched.size(); ++i) info.error += (i ? ", " : "") + info.searched[i];
        info.error += ")" + errors +
                      "\nInstall the Ultraleap hand tracking service, or name the library with --leapc-library PATH "
                      "or $LEAPC_LIBRARY.";
        return false;
    }
};

Vec3 vec(const leapc::Vector& v) { return {v.x, v.y, v.z}; }

// LeapC rotations are proper; the legacy convention negates x for left hands.
Mat3 basis(const leapc::Quaternion& q, bool left) { return quat_to_legacy_basis(q.x, q.y, q.z, q.w, left); }

template <class H>
Hand convert(const H& h) {
    Hand o;
    o.id = h.id;
    o.type = h.type == 0 ? HandType::Left : HandType::Right;
    const bool left = o.type == HandType::Left;
    o.confidence = h.confidence;
    o.pinch_strength = h.pinch_strength;
    o.grab_strength = h.grab_strength;
    o.palm.position = vec(h.palm.position);
    o.palm.stabilized_position = vec(h.palm.stabilized_position);
    o.palm.velocity = vec(h.palm.velocity);
    o.palm.normal = vec(h.palm.normal);
    o.palm.direction = vec(h.palm.direction);
    o.palm.width_mm = h.palm.width;
    for (int f = 0; f < 5; ++f) {
        const auto& d = h.digits[f];
        for (int b = 0; b < 4; ++b) {
            Bone& bone = o.digits[f].bones[b];
            bone.prev_joint = vec(d.bones[b].prev_joint);
            bone.next_joint = vec(d.bones[b].next_joint);
            bone.width_mm = d.bones[b].width;
            bone.basis = basis(d.bones[b].rotation, left);
        }
        o.digits[f].extended = d.is_extended != 0;
    }
    o.has_fingers = true;
    o.has_arm = true;
    o.arm.elbow = vec(h.arm.prev_joint);
    o.arm.wrist = vec(h.arm.next_joint);
    o.arm.width_mm = h.arm.width;
    o.arm.basis = basis(h.arm.rotation, left);
    return o;
}

class LeapCSource : public FrameSource {
public:
    explicit LeapCSource(std::string library) : library_path_(std::move(library)) {}
    ~LeapCSource() override { close(); }
    std::string name() const override { return "leapc"; }
    std::string device() const override { return device_; }

    void open() override {
        LeapCLibraryInfo info;
        if (!lib_.load(library_path_, info)) throw std::runtime_error(info.error);
        device_ = "LeapC " + lib_.layout + " (" + lib_.path + "), no device yet";
        emit("LeapC: loaded " + lib_.path + " (" + lib_.layout + " layout); connecting to the tracking service");
        connect();
    }

    PollStatus poll(Frame& out, int timeout_ms) override {
        if (!conn_) {
            if (steady_ns() >= retry_at_ns_) connect();
            if (!conn_) {
                std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 20)));
                return PollStatus::Timeout;
            }
        }
        alignas(8) unsigned char buf[64] = {};  // room for any message size (16 or 20 bytes)
        auto* msg = reinterpret_cast<leapc::ConnectionMessage*>(buf);
        const std::int64_t t0 = steady_ns();
        leapc::eLeapRS rs = lib_.poll(conn_, static_cast<std::uint32_t>(timeout_ms), msg);
        if (leapc::failed(rs)) {
            if (rs != leapc::kTimeout) {
                // Not connected (service down or restarting): keep polling;
                // if that lasts, make a fresh connection.
                if (!lost_since_ns_) lost_since_ns_ = t0;
                if (steady_ns() - lost_since_ns_ > 3'000'000'000LL) {
                    emit("LeapC: no tracking service for 3 s; opening a new connection", true);
                    disconnect();
                    retry_at_ns_ = steady_ns() + 500'000'000LL;
                    lost_since_ns_ = 0;
                }
                // A library that returns at once must not spin the thread.
                const std::int64_t spent_ms = (steady_ns() - t0) / 1000000;
                if (spent_ms < 5) std::this_thread::sleep_for(std::chrono::milliseconds(std::min(timeout_ms, 20)));
            }
            return PollStatus::Timeout;
        }
        switch (msg->type) {
            case leapc::kEventConnection:
                on_connected();
                return PollStatus::Timeout;
            case leapc::kEventConnectionLost:
                connected_ = false;
                lost_since_ns_ = steady_ns();
                emit("LeapC: connection to the tracking service lost; waiting for it to come back", true);
                return PollStatus::Timeout;
            case leapc::kEventDevice:
                if (msg->pointer) on_device(*static_cast<const leapc::DeviceEvent*>(msg->pointer));
                return PollStatus::Timeout;
            case leapc::kEventDeviceLost:
                emit("LeapC: device lost", true);
                device_ = "LeapC " + lib_.layout + ", device lost";
                return PollStatus::Timeout;
            case leapc::kEventDeviceFailure:
                emit("LeapC: device failure", true);
                return PollStatus::Timeout;
            case leapc::kEventTracking:
                lost_since_ns_ = 0;
                if (!msg->pointer) return PollStatus::Timeout;
                return lib_.v3 ? tracking(*static_cast<const leapc::TrackingEventV3*>(msg->pointer), out)
                               : tracking(*static_cast<const leapc::TrackingEvent*>(msg->pointer), out);
            default:
                return PollStatus::Timeout;
        }
    }

    void close() override { disconnect(); }

private:
    void connect() {
        leapc::Connection c = nullptr;
        leapc::eLeapRS rs = lib_.create(nullptr, &c);
        if (leapc::failed(rs) || !c) {
            emit("LeapC: LeapCreateConnection failed (0x" + hex(rs) + ")", true);
            retry_at_ns_ = steady_ns() + 1'000'000'000LL;
            return;
        }
        rs = lib_.open(c);
        if (leapc::failed(rs)) {
            emit("LeapC: LeapOpenConnection failed (0x" + hex(rs) + ")", true);
            lib_.destroy(c);
            retry_at_ns_ = steady_ns() + 1'000'000'000LL;
            return;
        }
        conn_ = c;
    }

    void disconnect() {
        if (!conn_) return;
        if (lib_.close) lib_.close(conn_);  // close, then destroy (4.0+)
        lib_.destroy(conn_);
        conn_ = nullptr;
        connected_ = false;
    }

    static std::string hex(std::uint32_t v) {
        char b[16];
        std::snprintf(b, sizeof b, "%08X", v);
        return b;
    }

    void on_connected() {
        connected_ = true;
        lost_since_ns_ = 0;
        // Without BackgroundFrames an unfocused program may get no frames.
        if (lib_.set_policy) lib_.set_policy(conn_, leapc::kPolicyBackgroundFrames, 0);
        std::string versions;
        if (lib_.get_version) {
            leapc::Version client{}, server{};
            if (!leapc::failed(lib_.get_version(conn_, leapc::kClientLibrary, &client)))
                versions += "client " + std::to_string(client.major) + "." + std::to_string(client.minor) + "." +
                            std::to_string(client.patch);
            if (!leapc::failed(lib_.get_version(conn_, leapc::kServerLibrary, &server)))
                versions += ", service " + std::to_string(server.major) + "." + std::to_string(server.minor) + "." +
                            std::to_string(server.patch);
        }
        service_ = versions.empty() ? "LeapC " + lib_.layout : "LeapC " + versions;
        device_ = service_ + (device_name_.empty() ? ", no device yet" : ", " + device_name_);
        emit("LeapC: connected to the tracking service" + (versions.empty() ? "" : " (" + versions + ")"));
    }

    void on_device(const leapc::DeviceEvent& e) {
        std::string what = "device " + std::to_string(e.device.id);
        if (lib_.open_device && lib_.device_info) {
            leapc::Device dev = nullptr;
            if (!leapc::failed(lib_.open_device(e.device, &dev)) && dev) {
                leapc::DeviceInfo info{};
                info.size = sizeof info;
                lib_.device_info(dev, &info);  // InsufficientBuffer: tells serial_length
                std::string serial;
                if (info.serial_length > 0 && info.serial_length < 4096) {
                    serial.assign(info.serial_length, '\0');
                    info.serial = serial.data();
                    if (leapc::failed(lib_.device_info(dev, &info))) serial.clear();
                    serial = serial.c_str();
                }
                what = std::string(leapc::pid_name(info.pid)) + (serial.empty() ? "" : ", serial " + serial);
                if (lib_.close_device) lib_.close_device(dev);
            }
        }
        device_name_ = what;
        device_ = (service_.empty() ? "LeapC " + lib_.layout : service_) + ", " + what;
        emit("LeapC: device attached: " + what);
    }

    template <class E>
    PollStatus tracking(const E& ev, Frame& out) {
        if (ev.nHands > 0 && !ev.pHands) return PollStatus::Timeout;
        if (ev.nHands > 64) {
            emit("LeapC: tracking event with " + std::to_string(ev.nHands) + " hands ignored (layout mismatch?)", true);
            return PollStatus::Timeout;
        }
        Frame f;
        f.id = ev.tracking_frame_id;
        f.timestamp_us = ev.info.timestamp;
        f.frame_rate = ev.framerate;
        // Pointers are valid only until the next poll: copy now.
        for (std::uint32_t i = 0; i < ev.nHands; ++i) f.hands.push_back(convert(ev.pHands[i]));
        out = std::move(f);
        return PollStatus::Frame;
    }

    std::string library_path_;
    Library lib_;
    leapc::Connection conn_ = nullptr;
    bool connected_ = false;
    std::int64_t lost_since_ns_ = 0, retry_at_ns_ = 0;
    std::string device_, service_, device_name_;
};

}  // namespace

LeapCLibraryInfo find_leapc_library(const std::string& explicit_path) {
    LeapCLibraryInfo info;
    Library lib;
    lib.load(explicit_path, info);
    return info;
}

std::unique_ptr<FrameSource> make_leapc_source(const std::string& library) {
    return std::make_unique<LeapCSource>(library);
}

}  // namespace rosemotion::capture
