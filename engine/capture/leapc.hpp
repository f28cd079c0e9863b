// The LeapC source: Ultraleap's tracking client library, loaded with dlopen
// at run time (no link-time dependency), polled on the capture thread.
//
// Library lookup, first hit wins: an explicit path (file, or a folder holding
// libLeapC.so / libLeapC.so.5), $LEAPC_LIBRARY, $LEAPSDK_INSTALL_LOCATION/lib,
// /usr/lib/ultraleap-hand-tracking-service, /opt/ultraleap/LeapSDK/lib, then
// the dynamic linker's own search for libLeapC.so.5 / libLeapC.so.
// The struct layout is chosen by symbol presence (docs/recording.md 4.2): no
// LeapCloseConnection -> the 3.x layout; LeapGetVersion -> 5.2 or later.
#pragma once

#include "capture/frame_source.hpp"

#include <memory>
#include <string>
#include <vector>

namespace rosemotion::capture {

struct LeapCLibraryInfo {
    bool found = false;
    std::string path;                   ///< the file dlopen accepted
    std::string layout;                 ///< "3.x", "4.x-5.1" or "5.2+"
    std::vector<std::string> searched;  ///< every place tried, in order
    std::string error;                  ///< why nothing was loaded
};

/// Where LeapC would be loaded from (loads and unloads it to check).
LeapCLibraryInfo find_leapc_library(const std::string& explicit_path = {});

/// A source for `record --source leapc`; open() throws std::runtime_error
/// with the places searched when no library is found.
std::unique_ptr<FrameSource> make_leapc_source(const std::string& library);

}  // namespace rosemotion::capture
