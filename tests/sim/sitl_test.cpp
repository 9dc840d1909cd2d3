// `dodeca sitl`'s physics and UDP loop against a client that speaks ArduPilot's side of the JSON
// SITL protocol as SIM_JSON.cpp does (tests/support/ardupilot_json_client.hpp): the server runs in a thread on an
// ephemeral port; each test takes at most a few seconds.

#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <thread>

#include "dodeca/config/builtins.hpp"
#include "dodeca/config/module_params.hpp"
#include "dodeca/dynamics/pseudo_inverse.hpp"
#include "dodeca/sim/sitl_server.hpp"
#include "dodeca/status.hpp"
#include "../support/ardupilot_json_client.hpp"

namespace dodeca::sim {
namespace {

using dodeca::test::ArduPilotJsonClient;

/// A server on an ephemeral port, run in a thread for the lifetime of the object.
struct ServerThread {
  explicit ServerThread(const PlantModel& plant, SitlOptions o = {}) : vehicle(plant, o) {
    SitlServerOptions so;
    so.port = 0;
    so.cancel = cancel;
    server = std::make_unique<SitlServer>(vehicle, so);
    thread = std::thread([this] { stats = server->run(); });
  }
  ~ServerThread() { stop(); }
  void stop() {
    cancel.request();
    if (thread.joinable()) thread.join();
  }
  int port() const { return server->port(); }
  CancelToken cancel;
  SitlVehicle vehicle;
  std::unique_ptr<SitlServer> server;
  SitlStats stats;
  std::thread thread;
};

/// The PWM (µs, rounded) whose input is u, with the default 1000..2000 mapping and u in [0, 1].
std::uint16_t pwm_of(double u, const PlantModel& p) {
  return static_cast<std::uint16_t>(std::lround(1000.0 + 1000.0 * std::clamp((u - p.u_min) / (p.u_max - p.u_min), 0.0, 1.0)));
}

/// Hover input of the plant (pseudo-inverse of the hover wrench).
VectorX hover_of(const PlantModel& p) {
  Wrench t_h = Wrench::Zero();
  t_h(kFz) = p.mass_kg * kGravity;
  return dynamics::pseudo_inverse(p.M_tt) * t_h;
}

void set_inputs(ArduPilotJsonClient& c, const VectorX& u, const PlantModel& p) {
  for (Eigen::Index i = 0; i < u.size(); ++i) c.servos[i] = pwm_of(u(i), p);
}

void fly(ArduPilotJsonClient& c, int frames) {
  for (int k = 0; k < frames; ++k) ASSERT_TRUE(c.update()) << "no reply to frame " << c.frame_counter;
}

TEST(SitlFrames, RollRightIsPositiveInBothPitchAndYawChangeSign) {
  // Roll right (right side down): about +x in FLU (y left goes up) and in FRD.
  EXPECT_EQ(flu_to_frd(Vector3(0.2, 0.0, 0.0)), Vector3(0.2, 0.0, 0.0));
  // Nose up is −y in FLU (z up towards x is +y; nose up takes x towards +z, a rotation about −y) and +y in FRD.
  EXPECT_EQ(flu_to_frd(Vector3(0.0, -0.3, 0.0)), Vector3(0.0, 0.3, 0.0));
  // Nose left is +z in FLU and −z in FRD (yaw to the right is +z down).
  EXPECT_EQ(flu_to_frd(Vector3(0.0, 0.0, 0.4)), Vector3(0.0, 0.0, -0.4));
  // The attitude: a vehicle pitched nose-up by 10° and yawed 30° to the left (towards west of north,
  // x_I being north, y_I west) has ArduPilot Euler angles pitch +10°, yaw −30°.
  const double d = M_PI / 180.0;
  const Eigen::Quaterniond q_IB = Eigen::AngleAxisd(30 * d, Vector3::UnitZ()) * Eigen::AngleAxisd(-10 * d, Vector3::UnitY());
  const Matrix3 R = attitude_ned_frd(q_IB).toRotationMatrix();
  EXPECT_NEAR(std::asin(-R(2, 0)), 10 * d, 1e-12);              // pitch
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), -30 * d, 1e-12);    // yaw
  EXPECT_NEAR(std::atan2(R(2, 1), R(2, 2)), 0.0, 1e-12);        // roll
  // The nose (body x) in NED: north and up (negative down), towards the west (negative east).
  const Vector3 nose = R.col(0);
  EXPECT_GT(nose.x(), 0.0);
  EXPECT_LT(nose.y(), 0.0);
  EXPECT_LT(nose.z(), 0.0);
}

TEST(SitlPacket, DecodesWhatArduPilotSendsAndRejectsTheRest) {
  ServoPacket p;
  p.frame_rate = 1200;
  p.frame_count = 0x01020304;
  for (int i = 0; i < 16; ++i) p.pwm[static_cast<std::size_t>(i)] = static_cast<std::uint16_t>(1000 + i);
  // The bytes of SIM_JSON.h's servo_packet_16, as the struct lays them out on a little-endian host.
  ArduPilotJsonClient::servo_packet_16 raw;
  raw.frame_rate = p.frame_rate;
  raw.frame_count = p.frame_count;
  for (int i = 0; i < 16; ++i) raw.pwm[i] = p.pwm[static_cast<std::size_t>(i)];
  static_assert(sizeof raw == kServoPacket16Bytes);
  static_assert(sizeof(ArduPilotJsonClient::servo_packet_32) == kServoPacket32Bytes);
  const std::vector<unsigned char> bytes = encode_servo_packet(p);
  ASSERT_EQ(bytes.size(), sizeof raw);
  EXPECT_EQ(std::memcmp(bytes.data(), &raw, sizeof raw), 0);
  ServoPacket back;
  ASSERT_EQ(decode_servo_packet(bytes.data(), bytes.size(), back), PacketVerdict::kOk);
  EXPECT_EQ(back.frame_count, p.frame_count);
  EXPECT_EQ(back.channels, 16);
  EXPECT_EQ(back.pwm[15], 1015);
  EXPECT_EQ(decode_servo_packet(bytes.data(), 39, back), PacketVerdict::kBadSize);
  std::vector<unsigned char> wrong = bytes;
  wrong[0] ^= 1;
  EXPECT_EQ(decode_servo_packet(wrong.data(), wrong.size(), back), PacketVerdict::kBadMagic);
  wrong = bytes;
  wrong[2] = wrong[3] = 0;
  EXPECT_EQ(decode_servo_packet(wrong.data(), wrong.size(), back), PacketVerdict::kBadFrameRate);
  p.channels = 32;
  const std::vector<unsigned char> wide = encode_servo_packet(p);
  EXPECT_EQ(wide.size(), kServoPacket32Bytes);
  EXPECT_EQ(decode_servo_packet(wide.data(), wide.size(), back), PacketVerdict::kOk);
  EXPECT_EQ(back.channels, 32);
  EXPECT_EQ(decode_servo_packet(wide.data(), kServoPacket16Bytes, back), PacketVerdict::kBadMagic);
}

TEST(SitlReply, IsCompactAndReadBackByArduPilotsParser) {
  SitlSensors s;
  s.timestamp_s = 1.25;
  s.accel_frd = Vector3(0.0, 0.0, -kGravity);
  const std::string r = sitl_reply(s);
  EXPECT_EQ(r.front(), '\n');
  EXPECT_EQ(r.back(), '\n');
  EXPECT_EQ(r.find(": "), std::string::npos);
  EXPECT_EQ(r.find(", "), std::string::npos);
  EXPECT_EQ(std::count(r.begin(), r.end(), '\n'), 2);
  EXPECT_NE(r.find("\"accel_body\":[0,0,-9.80665]"), std::string::npos) << r;
}

TEST(Sitl, RestsOnTheGroundBelowHoverAndReadsMinusG) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port());
  for (int i = 0; i < 16; ++i) c.servos[i] = 1000;  // disarmed
  fly(c, 600);
  set_inputs(c, 0.9 * hover_of(p), p);  // armed, below hover
  fly(c, 600);
  EXPECT_EQ(c.parsed, 1200) << "every reply, the first included, is read";
  EXPECT_NEAR(c.state.timestamp_s, 1200.0 / 1200.0, 1e-9);
  EXPECT_FLOAT_EQ(c.state.imu.accel_body.x, 0.0f);
  EXPECT_FLOAT_EQ(c.state.imu.accel_body.y, 0.0f);
  EXPECT_FLOAT_EQ(c.state.imu.accel_body.z, static_cast<float>(-kGravity));
  EXPECT_EQ(c.state.position.z, 0.0);
  EXPECT_EQ(c.state.velocity.z, 0.0f);
  EXPECT_EQ(c.state.imu.gyro.x, 0.0f);
  EXPECT_FLOAT_EQ(c.state.quaternion.q1, 1.0f);
  EXPECT_TRUE(srv.vehicle.on_ground());
}

TEST(Sitl, ClimbsAboveHoverWithTheModelsSpecificForce) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port());
  set_inputs(c, 1.3 * hover_of(p), p);
  fly(c, 1200);  // 1 s: the motor lag (50 ms) has settled
  // The model's specific force for the PWM actually sent (rounded to a microsecond).
  VectorX u(p.rotors());
  for (int i = 0; i < p.rotors(); ++i) u(i) = srv.vehicle.input_of_pwm(c.servos[i]);
  const Wrench t = p.M_tt * u;
  EXPECT_NEAR(c.state.imu.accel_body.z, -t(kFz) / p.mass_kg, 1e-4);
  EXPECT_NEAR(c.state.imu.accel_body.x, 0.0, 1e-4);
  EXPECT_GT(t(kFz), 1.25 * p.mass_kg * kGravity);
  EXPECT_LT(c.state.position.z, -0.5) << "climbed (NED down is negative)";
  EXPECT_LT(c.state.velocity.z, -1.0f);
  EXPECT_FALSE(srv.vehicle.on_ground());
}

/// After lift-off, a torque about FRD axis `a` (ArduPilot's roll, pitch, yaw) shows as a rate about
/// that axis with the same sign, and the other two stay an order of magnitude smaller.
void expect_torque_shows_in_gyro(const std::string& config, int a) {
  const PlantModel p = plant_from_configuration(builtin(config));
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port());
  const VectorX u_h = hover_of(p);
  set_inputs(c, 1.1 * u_h, p);
  fly(c, 240);
  ASSERT_FALSE(srv.vehicle.on_ground());
  const Vector3 before(c.state.imu.gyro.x, c.state.imu.gyro.y, c.state.imu.gyro.z);
  // The torque J α for 1.5 rad/s² about the axis (the inertia has products: a bare torque about x
  // would also turn the vehicle about y): well above the torque of the PWM's 1 µs rounding, and
  // within the input box.
  // ArduPilot's roll (+x FRD) is +x in FLU, its pitch (+y FRD, nose up) −y, its yaw (+z FRD, nose
  // right) −z: written out here, not through the server's flu_to_frd.
  const Vector3 alpha_B = 1.5 * Vector3(1.0, -1.0, -1.0).cwiseProduct(Vector3::Unit(a));
  Wrench t = Wrench::Zero();
  t.tail<3>() = p.inertia_kgm2 * alpha_B;
  const VectorX u = 1.1 * u_h + dynamics::pseudo_inverse(p.M_tt) * t;
  ASSERT_GT(u.minCoeff(), p.u_min) << config << " axis " << a;
  set_inputs(c, u, p);
  fly(c, 240);
  const Vector3 g = Vector3(c.state.imu.gyro.x, c.state.imu.gyro.y, c.state.imu.gyro.z) - before;
  EXPECT_GT(g(a), 0.15) << config << " axis " << a;
  for (int b = 0; b < 3; ++b) {
    if (b != a) {
      EXPECT_LT(std::abs(g(b)), 0.1 * g(a)) << config << " axis " << a << " leaks into " << b;
    }
  }
}

TEST(Sitl, TorqueAlongEachAxisShowsInThatGyroAxisWithArduPilotsSign) {
  for (const char* config : {"quadrotor", "omni-6"})
    for (int a = 0; a < 3; ++a) expect_torque_shows_in_gyro(config, a);
}

TEST(Sitl, BadPacketsAreDroppedAndCountedAndTheServerCarriesOn) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  ServerThread srv(p);
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(srv.port()));
  ::inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
  auto send = [&](const std::vector<unsigned char>& b) {
    ::sendto(fd, b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  };
  ServoPacket good;
  good.frame_rate = 1200;
  std::vector<unsigned char> b = encode_servo_packet(good);
  send(std::vector<unsigned char>(b.begin(), b.end() - 1));                        // 39 bytes
  send(std::vector<unsigned char>(3000, 0xff));                                    // far too long
  send({});                                                                        // empty
  std::vector<unsigned char> m = b;
  m[1] ^= 0x40;
  send(m);                                                                         // wrong magic
  good.channels = 32;
  std::vector<unsigned char> w = encode_servo_packet(good);
  w[0] = b[0];
  w[1] = b[1];
  send(w);                                                                         // 16-channel magic, 72 bytes
  std::vector<unsigned char> r = b;
  r[2] = r[3] = 0;
  send(r);                                                                         // frame_rate 0
  ::close(fd);
  ArduPilotJsonClient c(srv.port());
  for (int i = 0; i < 4; ++i) c.servos[i] = 0xffff;  // beyond PWM_MAX: clipped to u_max
  fly(c, 10);
  EXPECT_EQ(c.parsed, 10);
  srv.stop();
  EXPECT_EQ(srv.stats.dropped_size, 3u);
  EXPECT_EQ(srv.stats.dropped_magic, 2u);
  EXPECT_EQ(srv.stats.dropped_rate, 1u);
  EXPECT_EQ(srv.stats.frames, 10u);
  EXPECT_NE(summary(srv.stats).find("6 dropped (3 size, 2 magic, 1 frame rate)"), std::string::npos) << summary(srv.stats);
  EXPECT_TRUE(srv.stats.interrupted);
}

TEST(Sitl, ALowerFrameCountIsARestartFromRest) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port());
  set_inputs(c, 1.3 * hover_of(p), p);
  fly(c, 600);
  ASSERT_LT(c.state.position.z, -0.1);
  c.restart();
  for (int i = 0; i < 16; ++i) c.servos[i] = 1000;
  fly(c, 1);
  EXPECT_NEAR(c.state.timestamp_s, 1.0 / 1200.0, 1e-12);
  EXPECT_EQ(c.state.position.z, 0.0);
  EXPECT_EQ(c.state.velocity.z, 0.0f);
  srv.stop();
  EXPECT_EQ(srv.stats.restarts, 1u);
  EXPECT_EQ(srv.stats.frames, 601u);
}

TEST(Sitl, AFrameResentAfterALostReplyIsAnsweredWithoutStepping) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port());
  fly(c, 5);
  c.lose_next_reply = true;
  ASSERT_TRUE(c.update());  // ArduPilot's resend after 1 s without a reply
  EXPECT_EQ(c.resends, 1);
  EXPECT_NEAR(c.state.timestamp_s, 6.0 / 1200.0, 1e-12) << "the resent frame was not stepped twice";
  fly(c, 5);
  EXPECT_NEAR(c.state.timestamp_s, 11.0 / 1200.0, 1e-12);
  srv.stop();
  EXPECT_EQ(srv.stats.resent, 1u);
  EXPECT_EQ(srv.stats.frames, 11u);
}

TEST(Sitl, ThirtyTwoChannelPacketsDriveASixteenModuleVehicle) {
  const PlantModel p = plant_from_configuration(builtin("array-4x4"));
  ASSERT_EQ(p.rotors(), 16);
  ServerThread srv(p);
  ArduPilotJsonClient c(srv.port(), /*servo_32=*/true);
  set_inputs(c, 1.2 * hover_of(p), p);
  for (int i = 16; i < 32; ++i) c.servos[i] = 2000;  // outputs 17..32 drive no module
  fly(c, 1200);
  VectorX u(16);
  for (int i = 0; i < 16; ++i) u(i) = srv.vehicle.input_of_pwm(c.servos[i]);
  const Wrench t = p.M_tt * u;
  EXPECT_NEAR(c.state.imu.accel_body.z, -t(kFz) / p.mass_kg, 1e-4);
  EXPECT_LT(c.state.position.z, -0.2);
  EXPECT_LT(std::abs(c.state.imu.gyro.x) + std::abs(c.state.imu.gyro.y) + std::abs(c.state.imu.gyro.z), 1e-3);
  srv.stop();
  EXPECT_EQ(srv.stats.channels, 32);
}

TEST(Sitl, LowFrameRatesAreSubSteppedAndInputsMapLinearly) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  SitlVehicle v(p, {});
  EXPECT_EQ(v.input_of_pwm(0), p.u_min);
  EXPECT_EQ(v.input_of_pwm(900), p.u_min);
  EXPECT_DOUBLE_EQ(v.input_of_pwm(1250), p.u_min + 0.25 * (p.u_max - p.u_min));
  EXPECT_EQ(v.input_of_pwm(2100), p.u_max);
  ServoPacket pk;
  pk.frame_rate = 50;
  for (int i = 0; i < 4; ++i) pk.pwm[static_cast<std::size_t>(i)] = pwm_of(1.3 * hover_of(p)(i), p);
  SitlVehicle fine(p, {});
  ServoPacket pk_fine = pk;
  pk_fine.frame_rate = 1000;
  for (int k = 0; k < 50; ++k) v.step(pk);
  for (int k = 0; k < 1000; ++k) fine.step(pk_fine);
  EXPECT_NEAR(v.time(), 1.0, 1e-12);
  EXPECT_NEAR(v.state().x.z(), fine.state().x.z(), 1e-9) << "50 Hz frames are 20 sub-steps of 1 ms";
}

/// Random datagrams (seeded), a third of them with a valid size and magic and random PWM values and
/// frame rates: every decoded one steps the vehicle to a finite state and a parseable reply.
TEST(Sitl, RandomPacketsNeverLeaveTheStateNonFinite) {
  const PlantModel p = plant_from_configuration(builtin("omni-6"));
  SitlVehicle v(p, {});
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), size(0, 100), kind(0, 2);
  int stepped = 0;
  for (int k = 0; k < 3000; ++k) {
    std::vector<unsigned char> d(static_cast<std::size_t>(kind(rng) == 0 ? 40 : size(rng)));
    for (auto& b : d) b = static_cast<unsigned char>(byte(rng));
    if (d.size() == 40 && k % 2 == 0) {
      d[0] = kServoMagic16 & 0xff;
      d[1] = kServoMagic16 >> 8;
    }
    ServoPacket pk;
    if (decode_servo_packet(d.data(), d.size(), pk) != PacketVerdict::kOk) continue;
    const std::string r = sitl_reply(v.step(pk));
    ++stepped;
    ASSERT_TRUE(v.state().x.allFinite() && v.state().v.allFinite() && v.state().omega.allFinite());
    ASSERT_EQ(r.find("nan"), std::string::npos) << r;
    ASSERT_EQ(r.find("inf"), std::string::npos) << r;
    ASSERT_GE(v.state().x.z(), 0.0);
  }
  EXPECT_GT(stepped, 400);
  EXPECT_EQ(v.non_finite_resets(), 0);
}

TEST(SitlServer, RefusesAnAddressItCannotBind) {
  const PlantModel p = plant_from_configuration(builtin("quadrotor"));
  SitlVehicle v(p, {});
  SitlServerOptions o;
  o.address = "not-an-address";
  EXPECT_THROW({ SitlServer s(v, o); }, InputError);
  o.address = "127.0.0.1";
  o.port = 0;
  SitlServer first(v, o);
  o.port = first.port();
  EXPECT_THROW({ SitlServer s(v, o); }, InputError);  // in use
}

}  // namespace
}  // namespace dodeca::sim
