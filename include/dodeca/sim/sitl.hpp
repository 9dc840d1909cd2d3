#pragma once
/// @file The physics side of ArduPilot's JSON software-in-the-loop backend (docs/flight.md, "Fly it
/// in ArduPilot SITL"): the servo packet ArduPilot sends, the sensor reply it reads, the conversions
/// from dodeca's frames to ArduPilot's, and the vehicle world one packet advances (lockstep, the
/// ground, restarts). The UDP loop around it is sitl_server.hpp.
///
/// Frames. dodeca: body B is x forward, y left, z up (FLU); the inertial frame I has z up.
/// ArduPilot: body FRD (x forward, y right, z down), earth NED. Both maps are the rotation by 180°
/// about x, D = diag(1, −1, −1): v_FRD = D v_B, p_NED = D p_I (north = x_I, east = −y_I,
/// down = −z_I), R_NED,FRD = D R_IB D, i.e. the quaternion (w, x, −y, −z) of q_IB. So a roll to the
/// right is a positive x rate in both frames, pitch and yaw rates change sign, and the specific
/// force at rest, +g along z_B, reads (0, 0, −g) in FRD.

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dodeca/atomic_file.hpp"
#include "dodeca/sim/flight_engine.hpp"
#include "dodeca/sim/rigid_body.hpp"
#include "dodeca/sim/wake.hpp"

namespace dodeca::sim {

/// Magic of the 16-channel servo packet (SIM_JSON.h, servo_packet_16).
inline constexpr std::uint16_t kServoMagic16 = 18458;
/// Magic of the 32-channel servo packet (SERVO_32_ENABLE; SIM_JSON.h, servo_packet_32).
inline constexpr std::uint16_t kServoMagic32 = 29569;
/// Sizes in bytes: uint16 magic, uint16 frame_rate, uint32 frame_count, uint16 pwm[16 or 32].
inline constexpr std::size_t kServoPacket16Bytes = 40;
inline constexpr std::size_t kServoPacket32Bytes = 72;
inline constexpr int kMaxServoChannels = 32;
/// Longest integration step (s): a frame of a lower frame rate is split into equal sub-steps of at
/// most this (the 1 kHz of `dodeca simulate`).
inline constexpr double kSitlMaxSubstep = 1e-3;

/// One servo packet as ArduPilot sends it (little-endian on the wire).
struct ServoPacket {
  std::uint16_t frame_rate = 0;   ///< Hz: the frame lasts 1/frame_rate of physics time
  std::uint32_t frame_count = 0;  ///< +1 per frame; lower than the last one after a SITL restart
  int channels = 16;              ///< 16 (magic 18458) or 32 (magic 29569)
  std::array<std::uint16_t, kMaxServoChannels> pwm{};  ///< µs; pwm[i] is servo output i+1
};

/// What the decoder made of a datagram.
enum class PacketVerdict { kOk, kBadSize, kBadMagic, kBadFrameRate };

/// Reads a datagram of `size` bytes. A size other than 40 or 72 is kBadSize; a magic that does not
/// match the size (18458 with 40 bytes, 29569 with 72) kBadMagic; frame_rate 0 kBadFrameRate.
/// Never reads past `size`.
[[nodiscard]] PacketVerdict decode_servo_packet(const unsigned char* data, std::size_t size, ServoPacket& out);

/// The datagram ArduPilot sends for `p` (40 or 72 bytes, little-endian): what the tests' client
/// and the benchmark send.
[[nodiscard]] std::vector<unsigned char> encode_servo_packet(const ServoPacket& p);

/// The sensor reply, in ArduPilot's frames.
struct SitlSensors {
  double timestamp_s = 0.0;                  ///< physics time
  Vector3 gyro_frd = Vector3::Zero();        ///< body rates (rad/s), FRD
  Vector3 accel_frd = Vector3::Zero();       ///< specific force (m/s²), FRD
  Vector3 position_ned = Vector3::Zero();    ///< m
  Vector3 velocity_ned = Vector3::Zero();    ///< m/s
  Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();  ///< attitude of FRD in NED
};

/// The reply as ArduPilot reads it: "\n{...}\n", compact JSON (no space after a colon or a comma:
/// ArduPilot finds each key with strstr and reads the value right after `"key":`), with timestamp,
/// imu {gyro, accel_body}, position, velocity and quaternion [w, x, y, z]. The leading "\n" lets
/// ArduPilot's line splitter find the first reply too. The timestamp in %.17g (ArduPilot takes
/// its frame time from differences), the rest in %.9g; never NaN.
[[nodiscard]] std::string sitl_reply(const SitlSensors& s);

/// dodeca body (FLU) or inertial (z up) vector in ArduPilot's FRD or NED: (x, −y, −z).
[[nodiscard]] Vector3 flu_to_frd(const Vector3& v);
/// q_IB as the attitude of FRD in NED: (w, x, −y, −z).
[[nodiscard]] Eigen::Quaterniond attitude_ned_frd(const Eigen::Quaterniond& q_IB);

/// The vehicle world of a SITL run.
struct SitlOptions {
  Engine engine = Engine::kRk4;
  std::string mujoco_model;  ///< kMujoco: the MJCF (io::mjcf with modules_as_bodies = false)
  double motor_time_constant_s = kDefaultMotorTimeConstant;
  WakeOptions wake;
  int pwm_min = 1000;  ///< µs giving u_min (MOT_PWM_MIN of the parameter file)
  int pwm_max = 2000;  ///< µs giving u_max (MOT_PWM_MAX)
  /// Reason the options are invalid, or empty.
  [[nodiscard]] std::string validate() const;
};

/// The vehicle ArduPilot flies. Starts resting on the ground (z = 0, level, motors at u_min).
/// Ground: a plane at z_I = 0 that holds the vehicle (position and attitude kept, velocities zero)
/// whenever a step would take it below; it lifts off when the thrust exceeds the weight.
class SitlVehicle {
 public:
  /// @throws InputError for invalid options or plant, or a MuJoCo model that does not load.
  SitlVehicle(const PlantModel& plant, const SitlOptions& opt);

  /// Back to the initial state and time 0 (a SITL restart).
  void reset();
  /// Module input of a PWM: u_min + (pwm − pwm_min)/(pwm_max − pwm_min) (u_max − u_min), clipped
  /// to [u_min, u_max]; 0 (a stopped output) is u_min.
  [[nodiscard]] double input_of_pwm(std::uint16_t pwm) const;
  /// One lockstep frame: holds the packet's inputs (pwm[i] drives module i; modules without a
  /// channel get u_min) for 1/frame_rate, with the motor lag and the wake, and returns the sensors.
  SitlSensors step(const ServoPacket& p);
  /// The sensors of the current state (the last step's specific force).
  [[nodiscard]] SitlSensors sensors() const;

  [[nodiscard]] const RigidBodyState& state() const noexcept { return s_; }
  [[nodiscard]] const VectorX& command() const noexcept { return u_cmd_; }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] bool on_ground() const noexcept { return on_ground_; }
  [[nodiscard]] const PlantModel& plant() const noexcept { return plant_; }
  /// Steps whose state came out non-finite and were reset instead (never expected).
  [[nodiscard]] long non_finite_resets() const noexcept { return non_finite_resets_; }

 private:
  void substep(double h);
  PlantModel plant_;
  SitlOptions opt_;
  std::unique_ptr<BodyEngine> body_;
  RigidBodyState s_;
  VectorX u_cmd_;
  Vector3 specific_force_B_ = Vector3::Zero();
  double t_ = 0.0;
  bool on_ground_ = true;
  long non_finite_resets_ = 0;
};

/// The CSV log of a SITL run, one row per stepped frame: t, frame_count, north, east, down, v_north,
/// v_east, v_down, roll_deg, pitch_deg, yaw_deg (ZYX of FRD in NED), gyro_x/y/z, accel_x/y/z (FRD),
/// on_ground, u0 … u(n−1) (the lagged inputs). The file appears complete (atomically) at commit().
class SitlCsvWriter {
 public:
  /// @throws InputError "--log: cannot write '<path>'".
  SitlCsvWriter(const std::string& path, int inputs);
  void add(std::uint32_t frame_count, const SitlSensors& s, const SitlVehicle& v);
  /// @throws InputError if a write failed.
  void commit();

 private:
  std::string path_;
  std::unique_ptr<AtomicFile> file_;
};

}  // namespace dodeca::sim
