// `rosemotion devices`: Leap sensors on USB and the tracking sources that can
// be reached (LeapC library and service, the WebSocket service), with the
// verdict of usb.hpp; --watch reports sensors coming and going.
#include "commands.hpp"

#include "capture/capture.hpp"
#include "capture/leapc.hpp"
#include "capture/sources.hpp"
#include "capture/usb.hpp"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

namespace rosemotion::app {

namespace {

struct DevicesArgs {
    std::string leapc_library, ws = "ws://127.0.0.1:6437/v6.json";
    int timeout_ms = 1000;
    double watch_s = 0;
};

struct Probe {
    bool reachable = false;
    std::string what;
};

// Opens a source and polls it until it reports a connection or time is up.
Probe probe(capture::FrameSource& src, int timeout_ms) {
    Probe p;
    try {
        src.open();
    } catch (const std::exception& e) {
        p.what = e.what();
        return p;
    }
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    Frame f;
    std::string last_error;
    bool frame_seen = false;
    while (std::chrono::steady_clock::now() < end) {
        if (src.poll(f, 50) == capture::PollStatus::Frame) frame_seen = true;
        for (auto& e : src.take_events()) {
            if (e.text.find("connected to") != std::string::npos) p.reachable = true;
            if (e.error) {
                last_error = e.text;
                for (const char* cut : {"; retrying"})
                    if (auto k = last_error.rfind(cut); k != std::string::npos) last_error.erase(k);
                if (last_error.rfind("ws: ", 0) == 0) last_error.erase(0, 4);
            }
        }
        if (p.reachable && (frame_seen || src.device().find("no device") == std::string::npos)) break;
    }
    try {
        src.close();
    } catch (...) {}
    src.take_events();
    p.what = p.reachable ? src.device()
                         : (last_error.empty() ? "no answer within " + std::to_string(timeout_ms) + " ms" : last_error);
    return p;
}

volatile std::sig_atomic_t g_stop = 0;
void devices_signal_handler(int) { g_stop = 1; }

int run_devices(const DevicesArgs& a) {
    capture::UsbScan usb = capture::scan_usb();
    std::printf("USB:        %s\n", usb.detail.c_str());
    for (auto& d : usb.devices)
        std::printf("            %s (%04x:%04x) at bus %d address %d\n", d.name.c_str(), d.vendor_id, d.product_id,
                    d.bus, d.address);

    capture::LeapCLibraryInfo lib = capture::find_leapc_library(a.leapc_library);
    bool service = false;
    if (!lib.found) {
        std::printf("LeapC:      library not found (looked in:");
        for (auto& s : lib.searched) std::printf(" %s", s.c_str());
        std::printf(")\n");
    } else {
        std::printf("LeapC:      %s (%s layout)\n", lib.path.c_str(), lib.layout.c_str());
        auto src = capture::make_leapc_source(lib.path);
        Probe p = probe(*src, a.timeout_ms);
        std::printf("            tracking service: %s%s\n",
                    p.reachable ? "connected, " : "not reachable: ", p.what.c_str());
        service = service || p.reachable;
    }
    {
        capture::SourceSettings ss;
        auto src = capture::make_source(a.ws, ss);
        Probe p = probe(*src, a.timeout_ms);
        std::printf("WebSocket:  %s: %s%s\n", a.ws.c_str(),
                    p.reachable ? "reachable, " : "not reachable: ", p.what.c_str());
        service = service || p.reachable;
    }
    std::printf("verdict:    %s\n", capture::presence_message(usb, service).c_str());
    std::printf("synthetic:  always available (rosemotion record --source synthetic)\n");

    if (a.watch_s > 0) {
        capture::UsbMonitor mon;
        std::string why;
        auto print = [](bool arrived, const capture::UsbLeapDevice& d) {
            std::printf("%s %s (%04x:%04x) at bus %d address %d\n",
                        arrived ? "plugged in:" : "unplugged: ", d.name.c_str(), d.vendor_id, d.product_id, d.bus,
                        d.address);
            std::fflush(stdout);
        };
        if (!mon.start(print, why)) {
            std::printf("watch:      cannot watch USB: %s\n", why.c_str());
            return 0;
        }
        std::printf("watch:      watching for %g s (%s; Ctrl-C stops)\n", a.watch_s,
                    mon.uses_hotplug() ? "hotplug events" : "polling every second");
        std::fflush(stdout);
        struct sigaction sa {};
        sa.sa_handler = devices_signal_handler;
        sigemptyset(&sa.sa_mask);
        sigaction(SIGINT, &sa, nullptr);
        sigaction(SIGTERM, &sa, nullptr);
        const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(a.watch_s);
        while (!g_stop && std::chrono::steady_clock::now() < end)
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        mon.stop();
    }
    return 0;
}

}  // namespace

void add_devices_command(CLI::App& app, CommandRunner& run) {
    auto* cmd = app.add_subcommand("devices", "List Leap sensors on USB and the tracking sources that can be reached");
    auto a = std::make_shared<DevicesArgs>();
    cmd->add_option("--leapc-library", a->leapc_library, "path of libLeapC.so (default: the usual places)");
    cmd->add_option("--ws", a->ws, "WebSocket service to try")->capture_default_str();
    cmd->add_option("--timeout", a->timeout_ms, "how long to wait for each service, ms")->capture_default_str();
    cmd->add_option("--watch", a->watch_s, "then watch USB for S seconds, printing sensors plugged in and out")
        ->check(CLI::PositiveNumber);
    cmd->callback([&run, a] { run = [a] { return run_devices(*a); }; });
}

}  // namespace rosemotion::app
