#include "rosemotion/capture/frame_source.hpp"
#include <stdexcept>
namespace rosemotion::capture {
std::unique_ptr<FrameSource> make_leapc_source(const std::string&) { throw std::invalid_argument("the LeapC source is not available in this build yet"); }
}
