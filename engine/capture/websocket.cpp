// The Leap WebSocket source (ws://HOST:6437/v6.json), on libwebsockets: the
// protocol of the native Leap services (v1-v2, Orion 3/4) and of Ultraleap's
// open-source bridge (docs/recording.md 3), with its quirks:
//  - the first message is a header: {"serviceVersion":...,"version":6}
//    (native) or {"version":6} (bridge); frames may come before nothing else;
//  - the client sends {"background":true} and {"focused":true}, as exact
//    strings without spaces (the bridge compares strings and copies them into
//    a 32-byte buffer), so that the native service streams to us unfocused;
//  - the bridge writes the bare token `undefined` for hands when it tracks
//    more than 2 hands: such messages are skipped and counted, never fatal;
//  - with several clients the bridge gives each frame to only one of them:
//    frame-id gaps are counted and explained once;
//  - left-hand bases with det +1 (bridge) are normalised by the frame parser;
//  - close code 1001 means "try a lower protocol version" (leapjs): the
//    client steps down v6 -> v5 ... -> v1;
//  - the service may restart: the client reconnects with a backoff.
#include "capture/frame_source.hpp"

#include "formats/leap/leap_recording.hpp"
#include "formats/take/take_file.hpp"
#include "solve/reconstruct.hpp"
#include "util/text_limits.hpp"

#include <libwebsockets.h>
#include <nlohmann/json.hpp>

#include <cstring>
#include <deque>
#include <stdexcept>

namespace rosemotion::capture {

namespace {

using json = nlohmann::json;

struct WsUrl {
    std::string host, path;
    int port = 6437;
};

WsUrl parse_url(const std::string& url) {
    WsUrl u;
    std::string rest = url.substr(5);  // after ws://
    std::size_t slash = rest.find('/');
    std::string hostport = rest.substr(0, slash);
    u.path = slash == std::string::npos ? "/v6.json" : rest.substr(slash);
    if (u.path == "/") u.path = "/v6.json";
    std::size_t colon = hostport.rfind(':');
    if (colon != std::string::npos && hostport.find(']') == std::string::npos) {
        std::string p = hostport.substr(colon + 1);
        hostport = hostport.substr(0, colon);
        char* end = nullptr;
        long v = std::strtol(p.c_str(), &end, 10);
        if (p.empty() || *end || v < 1 || v > 65535) throw std::invalid_argument("bad port \"" + p + "\" in " + url);
        u.port = static_cast<int>(v);
    }
    if (hostport.empty()) throw std::invalid_argument("no host in " + url);
    u.host = hostport;
    return u;
}

class WebSocketSource : public FrameSource {
public:
    explicit WebSocketSource(std::string url) : url_(std::move(url)), where_(parse_url(url_)) {
        protocol_version_ = 6;
        if (where_.path.size() > 7 && where_.path.rfind("/v", 0) == 0 &&
            where_.path.compare(where_.path.size() - 5, 5, ".json") == 0)
            protocol_version_ = std::atoi(where_.path.c_str() + 2);
        if (protocol_version_ < 1 || protocol_version_ > 7) protocol_version_ = 6;
    }
    ~WebSocketSource() override { close(); }

    std::string name() const override { return url_; }
    std::string device() const override { return device_; }

    void open() override {
        static const lws_protocols protocols[] = {
            {"rosemotion-leap", &WebSocketSource::callback, 0, 1 << 16, 0, nullptr, 0},
            {nullptr, nullptr, 0, 0, 0, nullptr, 0}};
        lws_set_log_level(0, nullptr);
        lws_context_creation_info info;
        std::memset(&info, 0, sizeof info);
        info.port = CONTEXT_PORT_NO_LISTEN;
        info.protocols = protocols;
        info.gid = static_cast<gid_t>(-1);
        info.uid = static_cast<uid_t>(-1);
        info.user = this;
        info.options = 0;
        ctx_ = lws_create_context(&info);
        if (!ctx_) throw std::runtime_error("cannot create a libwebsockets context");
        device_ = "Leap WebSocket service at " + where_.host + ":" + std::to_string(where_.port) + " (not connected)";
        connect();
    }

    PollStatus poll(Frame& out, int timeout_ms) override {
        if (queue_.empty() && ctx_) {
            // lws_service waits for the next socket event or timer; the timer
            // bounds the wait by the poll timeout.
            lws_sul_schedule(
                ctx_, 0, &timeout_sul_, [](lws_sorted_usec_list_t*) {}, static_cast<lws_usec_t>(timeout_ms) * 1000);
            lws_service(ctx_, 0);
            if (reconnect_due_) {
                reconnect_due_ = false;
                connect();
            }
        }
        if (queue_.empty()) return PollStatus::Timeout;
        out = std::move(queue_.front());
        queue_.pop_front();
        return PollStatus::Frame;
    }

    void close() override {
        if (ctx_) {
            closing_ = true;  // the context's own close callbacks are not news
            lws_sul_cancel(&timeout_sul_);
            lws_sul_cancel(&reconnect_timer_.sul);
            lws_context_destroy(ctx_);
            ctx_ = nullptr;
            wsi_ = nullptr;
        }
        if (invalid_messages_ > 0)
            emit("ws: " + std::to_string(invalid_messages_) +
                 " messages from the service were not valid frames and were skipped");
        if (skipped_ids_ > 0) emit("ws: " + std::to_string(skipped_ids_) + " frame ids were skipped by the stream");
    }

private:
    void connect() {
        lws_client_connect_info cc;
        std::memset(&cc, 0, sizeof cc);
        path_ = "/v" + std::to_string(protocol_version_) + ".json";
        if (where_.path != "/v6.json" && protocol_version_ == 6) path_ = where_.path;
        cc.context = ctx_;
        cc.address = where_.host.c_str();
        cc.port = where_.port;
        cc.path = path_.c_str();
        cc.host = where_.host.c_str();
        cc.origin = where_.host.c_str();
        cc.ssl_connection = 0;
        cc.local_protocol_name = "rosemotion-leap";
        cc.pwsi = &wsi_;
        header_seen_ = false;
        close_code_ = 0;
        if (!lws_client_connect_via_info(&cc)) schedule_reconnect("cannot start a connection");
    }

    void schedule_reconnect(const std::string& why) {
        wsi_ = nullptr;
        if (!why.empty() && why != last_problem_) {
            emit("ws: " + why + "; retrying", true);
            last_problem_ = why;
        }
        backoff_ms_ = backoff_ms_ == 0 ? 250 : std::min(backoff_ms_ * 2, 2000);
        lws_sul_schedule(ctx_, 0, &reconnect_timer_.sul, &WebSocketSource::on_reconnect_timer,
                         static_cast<lws_usec_t>(backoff_ms_) * 1000);
    }

    static void on_reconnect_timer(lws_sorted_usec_list_t* sul) {
        // The sul is the first member of a Timer, which knows its source.
        reinterpret_cast<Timer*>(sul)->self->reconnect_due_ = true;
    }

    void send(const char* text) {
        outgoing_.emplace_back(text);
        if (wsi_) lws_callback_on_writable(wsi_);
    }

    void on_message(const std::string& text) {
        if (json_nesting_beyond(text) != std::string::npos) {  // before nlohmann builds a tree of it
            note_invalid(text, "JSON nested too deep");
            return;
        }
        json j;
        try {
            j = json::parse(text);
        } catch (const json::exception&) {
            note_invalid(text, "not valid JSON");
            return;
        }
        if (!j.is_object()) {
            note_invalid(text, "not a JSON object");
            return;
        }
        if (j.contains("version") && !j.contains("timestamp") && !j.contains("hands")) {
            header_seen_ = true;
            backoff_ms_ = 0;
            last_problem_.clear();
            std::string service = j.contains("serviceVersion") && j["serviceVersion"].is_string()
                                      ? "Leap service " + j["serviceVersion"].get<std::string>()
                                      : "Ultraleap WebSocket bridge";
            int v = j["version"].is_number() ? j["version"].get<int>() : protocol_version_;
            device_ =
                service + ", protocol v" + std::to_string(v) + " at " + where_.host + ":" + std::to_string(where_.port);
            emit("ws: connected to " + device_);
            // Exact strings: the bridge compares them verbatim.
            send("{\"background\":true}");
            send("{\"focused\":true}");
            return;
        }
        if (j.contains("event")) {
            const json& e = j["event"];
            std::string type = e.value("type", std::string());
            const json state = e.contains("state") ? e["state"] : json();
            if (type == "deviceEvent" && state.is_object()) {
                bool attached = state.value("attached", false), streaming = state.value("streaming", false);
                std::string kind =
                    state.contains("type") && state["type"].is_string() ? state["type"].get<std::string>() : "device";
                emit(std::string("ws: ") + kind + (attached ? " attached" : " removed") +
                     (attached ? (streaming ? ", streaming" : ", not streaming") : ""));
            } else if (type == "deviceConnect") {
                emit(std::string("ws: device ") +
                     (state.is_boolean() && state.get<bool>() ? "connected" : "disconnected"));
            }
            return;
        }
        Frame f;
        bool had_bases = true;
        std::string error;
        if (!parse_v6_frame_json(text, f, had_bases, &error, &history_)) {
            note_invalid(text, error.empty() ? "neither a frame nor a known message" : error);
            return;
        }
        f.host_time_us = unix_time_us();
        if (have_last_ && f.id > last_id_ + 1 && f.id - last_id_ < 1000000) {
            if (skipped_ids_ == 0)
                emit("ws: frame ids skip (" + std::to_string(last_id_) + " -> " + std::to_string(f.id) +
                     "): frames are missing (dropped by the service, or another client is connected: the Ultraleap "
                     "bridge sends each frame to one client only)");
            skipped_ids_ += f.id - last_id_ - 1;
        }
        if (have_last_ && f.timestamp_us <= last_ts_) emit("ws: timestamps went back: the service restarted");
        have_last_ = true;
        last_id_ = f.id;
        last_ts_ = f.timestamp_us;
        if (!had_bases && !warned_bases_) {
            warned_bases_ = true;
            emit("ws: frames carry no bone bases (old protocol): reconstructed from joint positions");
        }
        if (!warned_carpals_)
            for (const Hand& h : f.hands)
                if (h.carpals_estimated) {  // the take records it per hand (docs/skeleton.md 6.2)
                    warned_carpals_ = true;
                    emit("ws: frames carry no carpal positions: metacarpal bases estimated from the phalanges");
                    break;
                }
        queue_.push_back(std::move(f));
    }

    void note_invalid(const std::string& text, const std::string& why) {
        if (invalid_messages_++ == 0) {
            std::string hint = text.find("undefined") != std::string::npos
                                   ? " (the Ultraleap bridge writes `undefined` when it tracks more than 2 hands)"
                                   : "";
            emit("ws: skipped a message that is not a valid frame: " + why.substr(0, 120) + hint, true);
        }
    }

    static int callback(lws* wsi, lws_callback_reasons reason, void* /*user*/, void* in, size_t len) {
        lws_context* ctx = lws_get_context(wsi);
        auto* self = ctx ? static_cast<WebSocketSource*>(lws_context_user(ctx)) : nullptr;
        if (!self || self->closing_) return 0;
        switch (reason) {
            case LWS_CALLBACK_CLIENT_ESTABLISHED:
                self->connected_ = true;
                self->message_.clear();
                break;
            case LWS_CALLBACK_CLIENT_RECEIVE:
                self->message_.append(static_cast<const char*>(in), len);
                if (lws_is_final_fragment(wsi) && lws_remaining_packet_payload(wsi) == 0) {
                    std::string m;
                    m.swap(self->message_);
                    self->on_message(m);
                }
                break;
            case LWS_CALLBACK_CLIENT_WRITEABLE:
                if (!self->outgoing_.empty()) {
                    const std::string& m = self->outgoing_.front();
                    std::string buf(LWS_PRE + m.size(), '\0');
                    std::memcpy(buf.data() + LWS_PRE, m.data(), m.size());
                    if (lws_write(wsi, reinterpret_cast<unsigned char*>(buf.data()) + LWS_PRE, m.size(),
                                  LWS_WRITE_TEXT) < static_cast<int>(m.size()))
                        return -1;
                    self->outgoing_.pop_front();
                    if (!self->outgoing_.empty()) lws_callback_on_writable(wsi);
                }
                break;
            case LWS_CALLBACK_WS_PEER_INITIATED_CLOSE:
                if (len >= 2) {
                    const auto* b = static_cast<const unsigned char*>(in);
                    self->close_code_ = (b[0] << 8) | b[1];
                }
                break;
            case LWS_CALLBACK_CLIENT_CONNECTION_ERROR:
                self->connected_ = false;
                self->outgoing_.clear();
                self->schedule_reconnect(std::string("cannot connect to ") + self->url_ + ": " +
                                         (in ? static_cast<const char*>(in) : "error"));
                break;
            case LWS_CALLBACK_CLIENT_CLOSED: {
                const bool was = self->connected_;
                self->connected_ = false;
                self->outgoing_.clear();
                if (self->close_code_ == 1001 && !self->header_seen_ && self->protocol_version_ > 1) {
                    --self->protocol_version_;
                    self->emit("ws: the service refused the protocol (close 1001): trying v" +
                               std::to_string(self->protocol_version_));
                    self->backoff_ms_ = 0;
                    self->schedule_reconnect("");
                    break;
                }
                if (was) {
                    self->emit(
                        "ws: connection lost (close code " + std::to_string(self->close_code_) + "): reconnecting",
                        true);
                    self->last_problem_.clear();
                    self->device_ = "Leap WebSocket service at " + self->where_.host + ":" +
                                    std::to_string(self->where_.port) + " (reconnecting)";
                }
                self->backoff_ms_ = 0;
                self->schedule_reconnect("");
                break;
            }
            default:
                break;
        }
        return 0;
    }

    std::string url_;
    ReconstructHistory history_;  // rebuilt bases of old protocols continue over the frames (docs/skeleton.md 7.2)
    WsUrl where_;
    std::string path_;
    int protocol_version_ = 6;
    lws_context* ctx_ = nullptr;
    lws* wsi_ = nullptr;
    struct Timer {
        lws_sorted_usec_list_t sul;  // first: the callback casts back
        WebSocketSource* self;
    };
    lws_sorted_usec_list_t timeout_sul_{};
    Timer reconnect_timer_{{}, this};
    bool closing_ = false, reconnect_due_ = false, connected_ = false, header_seen_ = false, warned_bases_ = false,
         warned_carpals_ = false;
    int backoff_ms_ = 0, close_code_ = 0;
    std::string message_, last_problem_, device_;
    std::deque<std::string> outgoing_;
    std::deque<Frame> queue_;
    std::int64_t invalid_messages_ = 0, skipped_ids_ = 0, last_id_ = 0, last_ts_ = 0;
    bool have_last_ = false;
};

}  // namespace

std::unique_ptr<FrameSource> make_websocket_source(const std::string& url) {
    return std::make_unique<WebSocketSource>(url);
}

}  // namespace rosemotion::capture
