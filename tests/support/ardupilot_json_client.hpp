#pragma once
// ArduPilot's side of the JSON SITL protocol, written as ArduPilot writes it, so that the tests of
// `dodeca sitl` talk to the server as ArduPilot would (ArduPilot is not packaged for Debian).
// Source: ArduPilot/ardupilot libraries/SITL/SIM_JSON.h (servo_packet_16 / servo_packet_32, the
// state struct and the keytable) and libraries/SITL/SIM_JSON.cpp (output_servos, recv_fdm with its
// 100 ms receive timeout and the resend after 1 s without a reply, the '\n'-to-NUL line splitter
// and parse_sensors: strstr for the section and the key, the value read right after `"key":` with
// atof or sscanf("[%f, %f, %f]")). The quaternion (QUATERNION in SIM_JSON.h's keytable) is read
// the same way with four floats.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace dodeca::test {

class ArduPilotJsonClient {
 public:
  struct servo_packet_16 {
    uint16_t magic = 18458;  // constant magic value
    uint16_t frame_rate;
    uint32_t frame_count;
    uint16_t pwm[16];
  };
  struct servo_packet_32 {
    uint16_t magic = 29569;  // constant magic value
    uint16_t frame_rate;
    uint32_t frame_count;
    uint16_t pwm[32];
  };
  struct Vector3f {
    float x = 0, y = 0, z = 0;
  };
  struct Vector3d {
    double x = 0, y = 0, z = 0;
  };
  struct Quaternion {
    float q1 = 1, q2 = 0, q3 = 0, q4 = 0;
  };
  /// The fields of SIM_JSON.h's state that the reply carries.
  struct State {
    double timestamp_s = -1.0;
    struct {
      Vector3f gyro;
      Vector3f accel_body;
    } imu;
    Vector3d position;
    Quaternion quaternion;
    Vector3f velocity;
  };

  static constexpr int UDP_TIMEOUT_MS = 100;  // SIM_JSON.cpp

  ArduPilotJsonClient(int port, bool servo_32 = false) : servo_32_(servo_32) {
    sock_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    if (sock_ < 0) throw std::runtime_error("socket");
    target_.sin_family = AF_INET;
    target_.sin_port = htons(static_cast<uint16_t>(port));
    ::inet_pton(AF_INET, "127.0.0.1", &target_.sin_addr);
  }
  ~ArduPilotJsonClient() { ::close(sock_); }
  ArduPilotJsonClient(const ArduPilotJsonClient&) = delete;
  ArduPilotJsonClient& operator=(const ArduPilotJsonClient&) = delete;

  uint16_t rate_hz = 1200;
  uint32_t frame_counter = 0;
  uint16_t servos[32] = {};
  State state;
  int resends = 0;       ///< "No JSON sensor message received, resending servos"
  int parsed = 0;        ///< replies parse_sensors accepted
  bool lose_next_reply = false;  ///< reads the next reply and throws it away (a lost datagram)

  /// SIM_JSON::output_servos.
  void output_servos() {
    if (servo_32_) {
      servo_packet_32 pkt;
      pkt.frame_rate = rate_hz;
      pkt.frame_count = frame_counter;
      for (int i = 0; i < 32; i++) pkt.pwm[i] = servos[i];
      ::sendto(sock_, &pkt, sizeof(pkt), 0, reinterpret_cast<const sockaddr*>(&target_), sizeof target_);
    } else {
      servo_packet_16 pkt;
      pkt.frame_rate = rate_hz;
      pkt.frame_count = frame_counter;
      for (int i = 0; i < 16; i++) pkt.pwm[i] = servos[i];
      ::sendto(sock_, &pkt, sizeof(pkt), 0, reinterpret_cast<const sockaddr*>(&target_), sizeof target_);
    }
  }

  /// SIM_JSON::update: output_servos, then recv_fdm. Returns false if nothing came for `give_up_ms`
  /// (ArduPilot would wait forever).
  bool update(int give_up_ms = 5000) {
    output_servos();
    if (lose_next_reply) {
      lose_next_reply = false;
      uint8_t scratch[65000];
      recv(scratch, sizeof scratch, 1000);
    }
    return recv_fdm(give_up_ms);
  }

  /// A SITL restart: the frame counter starts again.
  void restart() {
    frame_counter = 0;
    sensor_buffer_len_ = 0;
  }

 private:
  ssize_t recv(uint8_t* buf, size_t size, int timeout_ms) {
    pollfd p{sock_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return -1;
    return ::recv(sock_, buf, size, 0);
  }

  /// SIM_JSON::recv_fdm.
  bool recv_fdm(int give_up_ms) {
    ssize_t ret = recv(&sensor_buffer_[sensor_buffer_len_], sizeof(sensor_buffer_) - sensor_buffer_len_, UDP_TIMEOUT_MS);
    uint32_t wait_ms = UDP_TIMEOUT_MS;
    int waited_ms = UDP_TIMEOUT_MS;
    while (ret <= 0) {
      if (waited_ms > give_up_ms) return false;
      ret = recv(&sensor_buffer_[sensor_buffer_len_], sizeof(sensor_buffer_) - sensor_buffer_len_, UDP_TIMEOUT_MS);
      wait_ms += UDP_TIMEOUT_MS;
      waited_ms += UDP_TIMEOUT_MS;
      if (wait_ms > 1000) {
        wait_ms = 0;
        ++resends;
        output_servos();
      }
    }
    // convert '\n' into nul
    while (uint8_t* p = static_cast<uint8_t*>(memchr(&sensor_buffer_[sensor_buffer_len_], '\n', ret))) *p = 0;
    sensor_buffer_len_ += ret;
    const uint8_t* p2 = static_cast<const uint8_t*>(memrchr(sensor_buffer_, 0, sensor_buffer_len_));
    if (p2 == nullptr || p2 == sensor_buffer_) return false;
    const uint8_t* p1 = static_cast<const uint8_t*>(memrchr(sensor_buffer_, 0, p2 - sensor_buffer_));
    if (p1 == nullptr) return false;
    const bool ok = parse_sensors(reinterpret_cast<const char*>(p1 + 1));
    memmove(sensor_buffer_, p2, sensor_buffer_len_ - (p2 - sensor_buffer_));
    sensor_buffer_len_ = sensor_buffer_len_ - (p2 - sensor_buffer_);
    frame_counter++;
    if (ok) ++parsed;
    return ok;
  }

  enum data_type { DATA_DOUBLE, DATA_VECTOR3F, DATA_VECTOR3D, QUATERNION };
  struct keytable {
    const char* section;
    const char* key;
    void* ptr;
    data_type type;
  };

  /// SIM_JSON::parse_sensors, for the required keys and the quaternion.
  bool parse_sensors(const char* json) {
    keytable table[] = {
        {"", "timestamp", &state.timestamp_s, DATA_DOUBLE},
        {"imu", "gyro", &state.imu.gyro, DATA_VECTOR3F},
        {"imu", "accel_body", &state.imu.accel_body, DATA_VECTOR3F},
        {"", "position", &state.position, DATA_VECTOR3D},
        {"", "quaternion", &state.quaternion, QUATERNION},
        {"", "velocity", &state.velocity, DATA_VECTOR3F},
    };
    for (keytable& key : table) {
      const char* p = strstr(json, key.section);
      if (!p) return false;
      p += strlen(key.section) + 1;
      p = strstr(p, key.key);
      if (!p) return false;
      p += strlen(key.key) + 2;
      switch (key.type) {
        case DATA_DOUBLE: *static_cast<double*>(key.ptr) = atof(p); break;
        case DATA_VECTOR3F: {
          auto* v = static_cast<Vector3f*>(key.ptr);
          if (sscanf(p, "[%f, %f, %f]", &v->x, &v->y, &v->z) != 3) return false;
          break;
        }
        case DATA_VECTOR3D: {
          auto* v = static_cast<Vector3d*>(key.ptr);
          if (sscanf(p, "[%lf, %lf, %lf]", &v->x, &v->y, &v->z) != 3) return false;
          break;
        }
        case QUATERNION: {
          auto* q = static_cast<Quaternion*>(key.ptr);
          if (sscanf(p, "[%f, %f, %f, %f]", &q->q1, &q->q2, &q->q3, &q->q4) != 4) return false;
          break;
        }
      }
    }
    return true;
  }

  bool servo_32_;
  int sock_ = -1;
  sockaddr_in target_{};
  uint8_t sensor_buffer_[65000];
  uint32_t sensor_buffer_len_ = 0;
};

}  // namespace dodeca::test
