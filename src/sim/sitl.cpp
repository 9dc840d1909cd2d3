// The physics side of ArduPilot's JSON SITL backend: packets, replies, frames, the vehicle world.
#include "dodeca/sim/sitl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "dodeca/config/module_params.hpp"
#include "dodeca/sim/simulator.hpp"
#include "dodeca/status.hpp"

namespace dodeca::sim {
namespace {

std::uint16_t read_u16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | (static_cast<unsigned>(p[1]) << 8));
}

std::uint32_t read_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void put_u16(std::vector<unsigned char>& b, std::uint16_t v) {
  b.push_back(static_cast<unsigned char>(v & 0xff));
  b.push_back(static_cast<unsigned char>(v >> 8));
}

/// A number as the reply writes it: %.9g, and 0 for anything non-finite (never sent: the vehicle
/// resets a non-finite state; this keeps the reply parseable whatever happens).
void append_number(std::string& out, double v, const char* format = "%.9g") {
  char buf[40];
  std::snprintf(buf, sizeof buf, format, std::isfinite(v) ? v : 0.0);
  out += buf;
}

void append_vector(std::string& out, const double* v, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ',';
    append_number(out, v[i]);
  }
  out += ']';
}

}  // namespace

PacketVerdict decode_servo_packet(const unsigned char* data, std::size_t size, ServoPacket& out) {
  if (data == nullptr || (size != kServoPacket16Bytes && size != kServoPacket32Bytes)) return PacketVerdict::kBadSize;
  const std::uint16_t magic = read_u16(data);
  const bool wide = size == kServoPacket32Bytes;
  if (magic != (wide ? kServoMagic32 : kServoMagic16)) return PacketVerdict::kBadMagic;
  const std::uint16_t rate = read_u16(data + 2);
  if (rate == 0) return PacketVerdict::kBadFrameRate;
  out.frame_rate = rate;
  out.frame_count = read_u32(data + 4);
  out.channels = wide ? 32 : 16;
  out.pwm.fill(0);
  for (int i = 0; i < out.channels; ++i) out.pwm[static_cast<std::size_t>(i)] = read_u16(data + 8 + 2 * i);
  return PacketVerdict::kOk;
}

std::vector<unsigned char> encode_servo_packet(const ServoPacket& p) {
  std::vector<unsigned char> b;
  const bool wide = p.channels > 16;
  b.reserve(wide ? kServoPacket32Bytes : kServoPacket16Bytes);
  put_u16(b, wide ? kServoMagic32 : kServoMagic16);
  put_u16(b, p.frame_rate);
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<unsigned char>((p.frame_count >> (8 * k)) & 0xff));
  for (int i = 0; i < (wide ? 32 : 16); ++i) put_u16(b, p.pwm[static_cast<std::size_t>(i)]);
  return b;
}

std::string sitl_reply(const SitlSensors& s) {
  std::string out = "\n{\"timestamp\":";
  out.reserve(320);
  append_number(out, s.timestamp_s, "%.17g");  // a double in ArduPilot: its frame time comes from differences
  out += ",\"imu\":{\"gyro\":";
  append_vector(out, s.gyro_frd.data(), 3);
  out += ",\"accel_body\":";
  append_vector(out, s.accel_frd.data(), 3);
  out += "},\"position\":";
  append_vector(out, s.position_ned.data(), 3);
  out += ",\"velocity\":";
  append_vector(out, s.velocity_ned.data(), 3);
  out += ",\"quaternion\":";
  const double q[4] = {s.q_ned_frd.w(), s.q_ned_frd.x(), s.q_ned_frd.y(), s.q_ned_frd.z()};
  append_vector(out, q, 4);
  out += "}\n";
  return out;
}

Vector3 flu_to_frd(const Vector3& v) { return {v.x(), -v.y(), -v.z()}; }

Eigen::Quaterniond attitude_ned_frd(const Eigen::Quaterniond& q_IB) {
  return {q_IB.w(), q_IB.x(), -q_IB.y(), -q_IB.z()};
}

std::string SitlOptions::validate() const {
  if (!(motor_time_constant_s > 0.0) || !std::isfinite(motor_time_constant_s))
    return "--motor-tau: must be finite and > 0";
  if (pwm_min < 1 || pwm_max > 65535 || pwm_max <= pwm_min)
    return "--pwm-max: must exceed --pwm-min (" + std::to_string(pwm_min) + "), got " + std::to_string(pwm_max);
  if (engine == Engine::kMujoco && mujoco_model.empty()) return "mujoco_model: the mujoco engine needs the vehicle's MJCF";
  return wake.validate();
}

SitlVehicle::SitlVehicle(const PlantModel& plant, const SitlOptions& opt) : plant_(plant), opt_(opt) {
  if (const std::string why = opt_.validate(); !why.empty()) throw InputError(why);
  if (const std::string why = plant_.validate(); !why.empty()) throw InputError(why);
  body_ = make_body_engine(opt_.engine, plant_, opt_.motor_time_constant_s, opt_.mujoco_model);
  body_->set_effectiveness(wake_effectiveness(plant_, opt_.wake));
  reset();
}

void SitlVehicle::reset() {
  s_ = RigidBodyState{};
  s_.u = VectorX::Constant(plant_.rotors(), plant_.u_min);
  u_cmd_ = s_.u;
  specific_force_B_ = Vector3(0.0, 0.0, kGravity);  // resting: the ground carries the weight
  t_ = 0.0;
  on_ground_ = true;
}

double SitlVehicle::input_of_pwm(std::uint16_t pwm) const {
  if (pwm == 0) return plant_.u_min;
  const double a = (static_cast<double>(pwm) - opt_.pwm_min) / static_cast<double>(opt_.pwm_max - opt_.pwm_min);
  return std::clamp(plant_.u_min + a * (plant_.u_max - plant_.u_min), plant_.u_min, plant_.u_max);
}

void SitlVehicle::substep(double h) {
  const RigidBodyState before = s_;
  body_->step(s_, u_cmd_, ExternalLoads{}, h);
  // The ground holds the vehicle when the step would take it below z = 0 (thrust below weight, or
  // a landing): inelastic and without sliding, the attitude kept.
  on_ground_ = s_.x.z() < 0.0 || (s_.x.z() == 0.0 && s_.v.z() <= 0.0);
  if (on_ground_) {
    s_.x = Vector3(before.x.x(), before.x.y(), 0.0);
    s_.q = before.q;
    s_.v.setZero();
    s_.omega.setZero();
  }
}

SitlSensors SitlVehicle::step(const ServoPacket& p) {
  const int n = plant_.rotors();
  for (int i = 0; i < n; ++i)
    u_cmd_(i) = i < p.channels ? input_of_pwm(p.pwm[static_cast<std::size_t>(i)]) : plant_.u_min;
  const double dt = 1.0 / std::max<double>(1.0, p.frame_rate);
  const int substeps = static_cast<int>(std::ceil(dt / kSitlMaxSubstep - 1e-9));
  const Vector3 v0 = s_.v;
  for (int k = 0; k < substeps; ++k) substep(dt / substeps);
  // Specific force over the frame: what an accelerometer integrates, (Δv/dt + g e_z) in B.
  specific_force_B_ = s_.q.conjugate() * ((s_.v - v0) / dt + Vector3(0.0, 0.0, kGravity));
  t_ += dt;
  if (!s_.x.allFinite() || !s_.v.allFinite() || !s_.omega.allFinite() || !s_.q.coeffs().allFinite() ||
      !s_.u.allFinite() || !specific_force_B_.allFinite()) {
    ++non_finite_resets_;
    reset();
  }
  return sensors();
}

SitlSensors SitlVehicle::sensors() const {
  SitlSensors out;
  out.timestamp_s = t_;
  out.gyro_frd = flu_to_frd(s_.omega);
  out.accel_frd = flu_to_frd(specific_force_B_);
  out.position_ned = flu_to_frd(s_.x);
  out.velocity_ned = flu_to_frd(s_.v);
  out.q_ned_frd = attitude_ned_frd(s_.q);
  return out;
}

SitlCsvWriter::SitlCsvWriter(const std::string& path, int inputs)
    : path_(path), file_(std::make_unique<AtomicFile>(path)) {
  if (!file_->ok()) throw InputError("--log: cannot write '" + path + "'");
  std::ostream& f = file_->stream();
  f.precision(9);
  f << "t,frame_count,north,east,down,v_north,v_east,v_down,roll_deg,pitch_deg,yaw_deg,gyro_x,gyro_y,gyro_z,"
       "accel_x,accel_y,accel_z,on_ground";
  for (int i = 0; i < inputs; ++i) f << ",u" << i;
  f << '\n';
}

void SitlCsvWriter::add(std::uint32_t frame_count, const SitlSensors& s, const SitlVehicle& v) {
  constexpr double kRadToDeg = 180.0 / std::numbers::pi;
  const Vector3 rpy = euler_rpy(s.q_ned_frd.toRotationMatrix()) * kRadToDeg;
  std::ostream& f = file_->stream();
  f << s.timestamp_s << ',' << frame_count;
  for (const Vector3* w : {&s.position_ned, &s.velocity_ned, &rpy, &s.gyro_frd, &s.accel_frd})
    f << ',' << (*w)(0) << ',' << (*w)(1) << ',' << (*w)(2);
  f << ',' << (v.on_ground() ? 1 : 0);
  for (Eigen::Index i = 0; i < v.state().u.size(); ++i) f << ',' << v.state().u(i);
  f << '\n';
}

void SitlCsvWriter::commit() {
  if (!file_->commit()) throw InputError("--log: cannot write '" + path_ + "'");
}

}  // namespace dodeca::sim
