#pragma once
// Numbers in the XML exports (URDF, MJCF, SDF): 12 significant digits, so a reader rebuilds the
// model to ~1e-12 relative, and values within tol::kPrintZero of zero written as 0 (no "-0", no
// 1e-17 round-off noise).

#include <cmath>
#include <cstdio>
#include <string>

#include "dodeca/tolerances.hpp"
#include "dodeca/types.hpp"

namespace dodeca::io::xml {

inline std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", std::abs(v) < tol::kPrintZero ? 0.0 : v);
  return buf;
}

/// "x y z".
inline std::string vec(const Vector3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

/// XML attribute text: & < > " escaped (configuration names are user text).
inline std::string escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}

}  // namespace dodeca::io::xml

namespace dodeca::io::xml {

/// Text inside an XML comment: "--" is not allowed there.
inline std::string comment_text(std::string s) {
  for (std::size_t k = s.find("--"); k != std::string::npos; k = s.find("--", k)) s.replace(k, 2, "- -");
  return s;
}

}  // namespace dodeca::io::xml
