#pragma once
/// @file The UDP loop of `dodeca sitl`: ArduPilot's JSON SITL backend sends a servo packet per
/// frame (sitl.hpp); each valid one advances the vehicle by one frame (lockstep) and is answered
/// with the sensor reply, to the address it came from. POSIX sockets, poll() with a timeout so that
/// a cancel request (Ctrl-C) ends the loop within kSitlPollMs.
///
/// Packets: a wrong size or magic, or frame_rate 0, is dropped and counted. A frame_count lower
/// than the last one is a SITL restart: the vehicle is reset first. The same frame_count again is
/// ArduPilot resending because no reply came: the last reply is sent again, nothing is stepped.

#include <cstdint>
#include <functional>
#include <string>

#include "dodeca/cancel.hpp"
#include "dodeca/sim/sitl.hpp"

namespace dodeca::sim {

/// How long one poll() waits (ms) before looking at the cancel token and the idle timeout.
inline constexpr int kSitlPollMs = 100;

struct SitlServerOptions {
  std::string address = "127.0.0.1";  ///< IPv4 address to listen on
  int port = 9002;                    ///< UDP port; 0 picks a free one (SitlServer::port())
  /// Seconds without a packet, once one came, after which run() returns (0: never).
  double idle_timeout_s = 0.0;
  /// Seconds between two status lines while packets flow.
  double status_interval_s = 10.0;
  CancelToken cancel;
  /// Status lines (connected, frame rate, restarts, packets and drops); empty: none.
  std::function<void(const std::string&)> status;
  /// Every stepped frame (the CSV log); empty: none.
  std::function<void(std::uint32_t frame_count, const SitlSensors&, const SitlVehicle&)> on_frame;
};

/// What a run did.
struct SitlStats {
  std::uint64_t packets = 0;        ///< datagrams received
  std::uint64_t frames = 0;         ///< frames stepped
  std::uint64_t resent = 0;         ///< repeated frame_count answered with the last reply
  std::uint64_t restarts = 0;       ///< frame_count went back: vehicle reset
  std::uint64_t dropped_size = 0;   ///< wrong size
  std::uint64_t dropped_magic = 0;  ///< magic not matching the size
  std::uint64_t dropped_rate = 0;   ///< frame_rate 0
  std::uint64_t send_errors = 0;    ///< replies sendto() refused
  int frame_rate = 0;               ///< of the last valid packet
  int channels = 0;                 ///< 16 or 32, of the last valid packet
  std::string peer;                 ///< "address:port" of the last sender
  bool interrupted = false;         ///< ended by the cancel token (else the idle timeout)
  [[nodiscard]] std::uint64_t dropped() const noexcept { return dropped_size + dropped_magic + dropped_rate; }
};

/// One status line of the counts: "12000 packets, 12000 frames at 1200 Hz, 0 resent, 0 restarts,
/// 0 dropped (0 size, 0 magic, 0 frame rate)".
[[nodiscard]] std::string summary(const SitlStats& s);

class SitlServer {
 public:
  /// Binds the socket. @throws InputError naming --address / --port if it cannot.
  SitlServer(SitlVehicle& vehicle, SitlServerOptions options);
  ~SitlServer();
  SitlServer(const SitlServer&) = delete;
  SitlServer& operator=(const SitlServer&) = delete;

  /// The bound port (the chosen one when the options asked for 0).
  [[nodiscard]] int port() const noexcept { return port_; }
  /// Serves until the cancel token is requested or the idle timeout passes.
  SitlStats run();

 private:
  void handle(const unsigned char* data, std::size_t size, const void* from, unsigned from_len, SitlStats& st);
  SitlVehicle& vehicle_;
  SitlServerOptions opt_;
  int fd_ = -1;
  int port_ = 0;
  bool have_last_ = false;
  std::uint32_t last_count_ = 0;
  std::string last_reply_;
};

}  // namespace dodeca::sim
