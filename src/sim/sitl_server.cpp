// The UDP loop of `dodeca sitl` (POSIX sockets).
#include "dodeca/sim/sitl_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "dodeca/status.hpp"

namespace dodeca::sim {
namespace {

/// Receive buffer: larger than the largest packet, so that an oversized datagram is seen as such
/// (MSG_TRUNC reports its real size) rather than read as a valid one.
constexpr std::size_t kReceiveBuffer = 2048;

std::string peer_text(const sockaddr_in& a) {
  char ip[INET_ADDRSTRLEN] = "?";
  ::inet_ntop(AF_INET, &a.sin_addr, ip, sizeof ip);
  return std::string(ip) + ":" + std::to_string(ntohs(a.sin_port));
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::string summary(const SitlStats& s) {
  return std::to_string(s.packets) + " packets, " + std::to_string(s.frames) + " frames at " +
         std::to_string(s.frame_rate) + " Hz, " + std::to_string(s.resent) + " resent, " + std::to_string(s.restarts) +
         " restarts, " + std::to_string(s.dropped()) + " dropped (" + std::to_string(s.dropped_size) + " size, " +
         std::to_string(s.dropped_magic) + " magic, " + std::to_string(s.dropped_rate) + " frame rate)";
}

SitlServer::SitlServer(SitlVehicle& vehicle, SitlServerOptions options) : vehicle_(vehicle), opt_(std::move(options)) {
  if (opt_.port < 0 || opt_.port > 65535)
    throw InputError("--port: must be in [0, 65535], got " + std::to_string(opt_.port));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(opt_.port));
  if (::inet_pton(AF_INET, opt_.address.c_str(), &a.sin_addr) != 1)
    throw InputError("--address: expected an IPv4 address such as 127.0.0.1, got '" + opt_.address + "'");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw InputError(std::string("--port: cannot open a UDP socket (") + std::strerror(errno) + ")");
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd_);
    fd_ = -1;
    throw InputError("--port: cannot listen on " + opt_.address + ":" + std::to_string(opt_.port) + " (" + why + ")");
  }
  socklen_t len = sizeof a;
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
}

SitlServer::~SitlServer() {
  if (fd_ >= 0) ::close(fd_);
}

void SitlServer::handle(const unsigned char* data, std::size_t size, const void* from, unsigned from_len,
                        SitlStats& st) {
  ServoPacket p;
  switch (decode_servo_packet(data, size, p)) {
    case PacketVerdict::kBadSize: ++st.dropped_size; return;
    case PacketVerdict::kBadMagic: ++st.dropped_magic; return;
    case PacketVerdict::kBadFrameRate: ++st.dropped_rate; return;
    case PacketVerdict::kOk: break;
  }
  const auto& sender = *static_cast<const sockaddr_in*>(from);
  const std::string peer = peer_text(sender);
  if (peer != st.peer && opt_.status) opt_.status("connected: ArduPilot at " + peer);
  if ((p.frame_rate != st.frame_rate || p.channels != st.channels) && opt_.status)
    opt_.status("frame rate " + std::to_string(p.frame_rate) + " Hz, " + std::to_string(p.channels) + " channels");
  st.peer = peer;
  st.frame_rate = p.frame_rate;
  st.channels = p.channels;
  if (have_last_ && p.frame_count == last_count_) {
    ++st.resent;
  } else {
    if (have_last_ && p.frame_count < last_count_) {
      ++st.restarts;
      vehicle_.reset();
      if (opt_.status)
        opt_.status("SITL restarted (frame " + std::to_string(p.frame_count) + " after " +
                    std::to_string(last_count_) + "): vehicle reset to rest on the ground");
    }
    const SitlSensors s = vehicle_.step(p);
    ++st.frames;
    last_reply_ = sitl_reply(s);
    have_last_ = true;
    last_count_ = p.frame_count;
    if (opt_.on_frame) opt_.on_frame(p.frame_count, s, vehicle_);
  }
  const ssize_t sent = ::sendto(fd_, last_reply_.data(), last_reply_.size(), 0, static_cast<const sockaddr*>(from),
                                static_cast<socklen_t>(from_len));
  if (sent != static_cast<ssize_t>(last_reply_.size())) ++st.send_errors;
}

SitlStats SitlServer::run() {
  SitlStats st;
  if (opt_.status) opt_.status("listening on " + opt_.address + ":" + std::to_string(port_) + " (UDP)");
  unsigned char buf[kReceiveBuffer];
  auto last_packet = std::chrono::steady_clock::now();
  auto last_status = last_packet;
  std::uint64_t packets_reported = 0;
  while (true) {
    if (opt_.cancel.requested()) {
      st.interrupted = true;
      break;
    }
    if (opt_.idle_timeout_s > 0.0 && st.packets > 0 && seconds_since(last_packet) > opt_.idle_timeout_s) break;
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, kSitlPollMs);
    if (ready <= 0) continue;  // timeout, or EINTR from the SIGINT that set the token
    // Drain what is queued before looking at the token again (a 1200 Hz peer never waits on us).
    while (true) {
      sockaddr_in from{};
      socklen_t from_len = sizeof from;
      const ssize_t got = ::recvfrom(fd_, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC, reinterpret_cast<sockaddr*>(&from),
                                     &from_len);
      if (got < 0) break;
      ++st.packets;
      last_packet = std::chrono::steady_clock::now();
      // MSG_TRUNC: `got` is the datagram's real size, possibly more than the buffer holds.
      handle(buf, static_cast<std::size_t>(got), &from, from_len, st);
      if (opt_.cancel.requested()) break;
    }
    if (opt_.status && st.packets != packets_reported && seconds_since(last_status) > opt_.status_interval_s) {
      opt_.status(summary(st));
      packets_reported = st.packets;
      last_status = std::chrono::steady_clock::now();
    }
  }
  return st;
}

}  // namespace dodeca::sim
