// USB presence of Leap sensors on libusb (usb.hpp).
#include "capture/usb.hpp"

#include <libusb.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <mutex>

namespace rosemotion::capture {

namespace {

struct KnownId {
    std::uint16_t vid, pid;
    const char* name;
    bool tracking;
};
// docs/recording.md 5 (librealuvc, Leap's udev rule, usbipd listings).
constexpr KnownId kKnown[] = {
    {0xF182, 0x0003, "Leap Motion Controller", true},
    {0x2936, 0x1202, "Ultraleap Rigel / SIR170 evaluation module", true},
    {0x2936, 0x1203, "Ultraleap SIR170", true},
    {0x2936, 0x1204, "Ultraleap 3Di", true},
    {0x2936, 0x1206, "Leap Motion Controller 2", true},
    {0x2936, 0x1001, "Ultraleap device (udev rule id 2936:1001)", true},
    {0x2936, 0x1002, "Ultraleap device (udev rule id 2936:1002)", true},
    {0x2936, 0x1003, "Ultraleap device (udev rule id 2936:1003)", true},
    {0x2936, 0x1004, "Ultraleap device (udev rule id 2936:1004)", true},
    {0x04B4, 0x00F3, "Leap Motion Controller in bootloader state (Cypress 04b4:00f3)", false},
    {0x04B4, 0x4720, "Leap Motion Controller in firmware-update state (Cypress 04b4:4720)", false},
};

std::string no_access_reason(int libusb_error) {
    std::error_code ec;
    if (!std::filesystem::exists("/dev/bus/usb", ec))
        return "no USB access: /dev/bus/usb does not exist (running in a container or sandbox? pass the USB bus in, "
               "e.g. `docker run --device /dev/bus/usb`)";
    return std::string("no USB access: libusb could not start (") + libusb_error_name(libusb_error) +
           "); check the permissions of /dev/bus/usb";
}

bool describe(libusb_device* dev, UsbLeapDevice& out) {
    libusb_device_descriptor d{};
    if (libusb_get_device_descriptor(dev, &d) != 0) return false;
    bool tracking = true;
    std::string name = leap_usb_device_name(d.idVendor, d.idProduct, &tracking);
    if (name.empty()) return false;
    out.vendor_id = d.idVendor;
    out.product_id = d.idProduct;
    out.name = name;
    out.tracking_mode = tracking;
    out.bus = libusb_get_bus_number(dev);
    out.address = libusb_get_device_address(dev);
    return true;
}

}  // namespace

std::string leap_usb_device_name(std::uint16_t vid, std::uint16_t pid, bool* tracking_mode) {
    for (const KnownId& k : kKnown)
        if (k.vid == vid && k.pid == pid) {
            if (tracking_mode) *tracking_mode = k.tracking;
            return k.name;
        }
    return {};
}

UsbScan scan_usb() {
    UsbScan s;
    libusb_context* ctx = nullptr;
    int rc = libusb_init(&ctx);
    if (rc != 0) {
        s.status = UsbStatus::NoAccess;
        s.detail = no_access_reason(rc);
        return s;
    }
    s.hotplug = libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0;
    libusb_device** list = nullptr;
    ssize_t n = libusb_get_device_list(ctx, &list);
    if (n < 0) {
        s.status = UsbStatus::NoAccess;
        s.detail = no_access_reason(static_cast<int>(n));
        libusb_exit(ctx);
        return s;
    }
    s.usb_devices_seen = static_cast<int>(n);
    for (ssize_t i = 0; i < n; ++i) {
        UsbLeapDevice d;
        if (describe(list[i], d)) s.devices.push_back(d);
    }
    libusb_free_device_list(list, 1);
    libusb_exit(ctx);
    std::error_code ec;
    if (n == 0 && !std::filesystem::exists("/dev/bus/usb", ec)) {
        s.status = UsbStatus::NoAccess;
        s.detail = no_access_reason(0);
    } else if (s.devices.empty()) {
        s.status = UsbStatus::NoSensor;
        s.detail = "no sensor: none of the " + std::to_string(n) + " USB devices is a Leap sensor";
    } else {
        s.status = UsbStatus::SensorPresent;
        s.detail = std::to_string(s.devices.size()) + " Leap sensor" + (s.devices.size() > 1 ? "s" : "") + " on USB";
    }
    return s;
}

std::string presence_message(const UsbScan& scan, bool service) {
    switch (scan.status) {
        case UsbStatus::NoAccess:
            return service ? "tracking service reachable (no USB access to see the sensor itself)"
                           : "no USB access, and no tracking service reachable";
        case UsbStatus::NoSensor:
            return service ? "no sensor on USB, but a tracking service is reachable (a remote or virtual device?)"
                           : "no sensor";
        case UsbStatus::SensorPresent: {
            bool all_boot = std::all_of(scan.devices.begin(), scan.devices.end(),
                                        [](const UsbLeapDevice& d) { return !d.tracking_mode; });
            if (all_boot) return "sensor in bootloader/firmware-update state: it cannot track until updated";
            return service ? "sensor and tracking service ready" : "sensor plugged in but no tracking service";
        }
    }
    return "?";
}

// ---- watching ----------------------------------------------------------------------

struct UsbMonitor::Impl {
    libusb_context* ctx = nullptr;
    libusb_hotplug_callback_handle handle = 0;
    std::thread thread;
    std::atomic<bool> stop{false};
    Callback callback;
    std::map<std::pair<int, int>, UsbLeapDevice> present;  // polling mode

    static int LIBUSB_CALL on_hotplug(libusb_context*, libusb_device* dev, libusb_hotplug_event event, void* user) {
        auto* self = static_cast<Impl*>(user);
        UsbLeapDevice d;
        if (describe(dev, d)) self->callback(event == LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED, d);
        return 0;
    }

    void poll_once() {
        libusb_device** list = nullptr;
        ssize_t n = libusb_get_device_list(ctx, &list);
        if (n < 0) return;
        std::map<std::pair<int, int>, UsbLeapDevice> now;
        for (ssize_t i = 0; i < n; ++i) {
            UsbLeapDevice d;
            if (describe(list[i], d)) now[{d.bus, d.address}] = d;
        }
        libusb_free_device_list(list, 1);
        for (auto& [k, d] : now)
            if (!present.count(k)) callback(true, d);
        for (auto& [k, d] : present)
            if (!now.count(k)) callback(false, d);
        present = std::move(now);
    }
};

UsbMonitor::UsbMonitor() : impl_(std::make_unique<Impl>()) {}
UsbMonitor::~UsbMonitor() { stop(); }

bool UsbMonitor::start(Callback callback, std::string& why) {
    Impl& m = *impl_;
    m.callback = std::move(callback);
    int rc = libusb_init(&m.ctx);
    if (rc != 0) {
        why = no_access_reason(rc);
        m.ctx = nullptr;
        return false;
    }
    std::error_code ec;
    if (!std::filesystem::exists("/dev/bus/usb", ec)) {
        libusb_device** list = nullptr;
        ssize_t n = libusb_get_device_list(m.ctx, &list);
        if (n >= 0) libusb_free_device_list(list, 1);
        if (n <= 0) {
            why = no_access_reason(0);
            libusb_exit(m.ctx);
            m.ctx = nullptr;
            return false;
        }
    }
    hotplug_ = libusb_has_capability(LIBUSB_CAP_HAS_HOTPLUG) != 0;
    if (hotplug_) {
        rc = libusb_hotplug_register_callback(
            m.ctx,
            static_cast<libusb_hotplug_event>(LIBUSB_HOTPLUG_EVENT_DEVICE_ARRIVED | LIBUSB_HOTPLUG_EVENT_DEVICE_LEFT),
            LIBUSB_HOTPLUG_ENUMERATE, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY, LIBUSB_HOTPLUG_MATCH_ANY,
            &Impl::on_hotplug, &m, &m.handle);
        if (rc != LIBUSB_SUCCESS) hotplug_ = false;
    }
    m.stop = false;
    m.thread = std::thread([&m, hp = hotplug_] {
        while (!m.stop) {
            if (hp) {
                timeval tv{0, 200000};
                libusb_handle_events_timeout_completed(m.ctx, &tv, nullptr);
            } else {
                m.poll_once();
                for (int i = 0; i < 10 && !m.stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        }
    });
    return true;
}

void UsbMonitor::stop() {
    Impl& m = *impl_;
    if (!m.ctx) return;
    m.stop = true;
    if (hotplug_) libusb_hotplug_deregister_callback(m.ctx, m.handle);  // wakes the event loop
    if (m.thread.joinable()) m.thread.join();
    libusb_exit(m.ctx);
    m.ctx = nullptr;
}

}  // namespace rosemotion::capture
