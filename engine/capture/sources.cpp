// Source names to sources (sources.hpp).
#include "capture/sources.hpp"

#include "capture/leapc.hpp"
#include "capture/replay.hpp"
#include "capture/synthetic.hpp"

#include <stdexcept>

namespace rosemotion::capture {

std::unique_ptr<FrameSource> make_websocket_source(const std::string& url);  // websocket.cpp

namespace {
bool starts_with(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
}  // namespace

std::unique_ptr<FrameSource> make_source(const std::string& spec, const SourceSettings& s) {
    if (spec == "synthetic" || starts_with(spec, "synthetic:")) {
        std::string motion = spec.size() > 10 ? spec.substr(10) : "";
        auto m = parse_synthetic_motion(motion);
        if (!m)
            throw std::invalid_argument("unknown synthetic motion \"" + motion + "\" (choose from " +
                                        synthetic_motion_names() + ")");
        SyntheticOptions o;
        o.motion = *m;
        o.rate_hz = s.rate_hz;
        o.seed = s.seed;
        o.realtime = !s.as_fast_as_possible;
        o.both_hands = s.hand == HandChoice::Both;
        o.hand = s.hand == HandChoice::Left ? HandType::Left : HandType::Right;
        if (!(o.rate_hz > 0) || o.rate_hz > 10000) throw std::invalid_argument("--rate must be in (0, 10000] Hz");
        return std::make_unique<SyntheticSource>(o);
    }
    if (starts_with(spec, "replay:")) {
        ReplayOptions o;
        o.path = spec.substr(7);
        if (o.path.empty()) throw std::invalid_argument("replay:FILE needs a file name");
        o.speed = s.as_fast_as_possible ? 0.0 : s.speed;
        o.loop = s.loop;
        return std::make_unique<ReplaySource>(o);
    }
    if (spec == "leapc") return make_leapc_source(s.leapc_library);
    if (starts_with(spec, "ws://")) return make_websocket_source(spec);
    if (starts_with(spec, "wss://"))
        throw std::invalid_argument("wss:// is not supported: the Leap services serve plain ws:// on port 6437");
    throw std::invalid_argument("unknown source \"" + spec +
                                "\" (expected synthetic[:MOTION], replay:FILE, leapc or ws://HOST:PORT)");
}

bool source_is_live(const std::string& spec, const SourceSettings& s) {
    if (spec == "synthetic" || starts_with(spec, "synthetic:") || starts_with(spec, "replay:"))
        return !s.as_fast_as_possible && !(starts_with(spec, "replay:") && s.speed == 0);
    return true;
}

}  // namespace rosemotion::capture
