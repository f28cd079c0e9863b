// USB presence of Leap sensors (libusb): which sensors are plugged in, by
// vendor/product id (docs/recording.md 5), watched with hotplug where libusb has
// it (polling otherwise). Only descriptors are read; nothing is opened or
// claimed, so this never disturbs a running tracking service. No part of it
// throws: without USB access (a container without /dev/bus/usb, missing
// permissions) it says so.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace rosemotion::capture {

struct UsbLeapDevice {
    std::uint16_t vendor_id = 0, product_id = 0;
    std::string name;  ///< e.g. "Leap Motion Controller 2"
    int bus = 0, address = 0;
    bool tracking_mode = true;  ///< false: bootloader / firmware-update state
};

/// The name of a Leap USB id, or empty if it is not one.
std::string leap_usb_device_name(std::uint16_t vendor_id, std::uint16_t product_id, bool* tracking_mode = nullptr);

enum class UsbStatus { NoAccess, NoSensor, SensorPresent };

struct UsbScan {
    UsbStatus status = UsbStatus::NoAccess;
    std::string detail;  ///< why there is no access, or what was found
    std::vector<UsbLeapDevice> devices;
    bool hotplug = false;      ///< libusb can report plug events here
    int usb_devices_seen = 0;  ///< all USB devices, Leap or not
};

/// Lists the Leap sensors on the USB buses.
UsbScan scan_usb();

/// The one-line verdict for the user: "no USB access", "no sensor", "sensor
/// plugged in but no tracking service", "sensor and tracking service ready",
/// or for no USB view: "tracking service reachable (no USB access to see the
/// sensor itself)".
std::string presence_message(const UsbScan& scan, bool tracking_service_reachable);

/// Watches for Leap sensors coming and going, on its own thread.
class UsbMonitor {
public:
    using Callback = std::function<void(bool arrived, const UsbLeapDevice&)>;
    UsbMonitor();
    ~UsbMonitor();
    /// Starts watching; false (and `why` says it) without USB access.
    bool start(Callback callback, std::string& why);
    void stop();
    bool uses_hotplug() const { return hotplug_; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    bool hotplug_ = false;
};

}  // namespace rosemotion::capture
