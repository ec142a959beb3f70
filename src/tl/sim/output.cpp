#include "tl/sim/output.h"

#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>


namespace tl {

namespace {
constexpr const char* kHeader =
    "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,r_fb,a,b,dcol,dped,F,x_d,y_d,z_d,"
    "x_s,y_s,z_s,phi_s,theta_s,psi_s,hlc_residual\n";

// Shortest round-trip decimal of v ("nan" for a not-applicable value): lossless, and
// as fast as any formatter measured here (about 32 ns a value).
void Append(std::string* buf, double v) {
  char tmp[32];
  const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
  buf->append(tmp, r.ptr);
  buf->push_back(',');
}
}  // namespace

CsvTrajectoryWriter::CsvTrajectoryWriter(const std::string& dir)
    : final_path_(dir + "/trajectory.csv"), tmp_path_(final_path_ + ".partial") {
  f_ = std::fopen(tmp_path_.c_str(), "wb");
  if (f_ == nullptr) {
    throw std::runtime_error(tmp_path_ + ": cannot write: " + std::strerror(errno));
  }
  buf_.reserve(1 << 16);
  buf_ = kHeader;
}

CsvTrajectoryWriter::~CsvTrajectoryWriter() {
  if (f_ != nullptr) {
    std::fclose(f_);
    std::remove(tmp_path_.c_str());
  }
}

void CsvTrajectoryWriter::Add(const LogRow& r) {
  Append(&buf_, r.t_s);
  for (int i = 0; i < 13; ++i) Append(&buf_, r.x[i]);
  for (double v : {r.u.a, r.u.b, r.u.dcol, r.u.dped, r.u.tension_N}) Append(&buf_, v);
  for (int i = 0; i < 3; ++i) Append(&buf_, r.p_d_N[i]);
  for (int i = 0; i < 3; ++i) Append(&buf_, r.deck.p_NS_N[i]);
  for (int i = 0; i < 3; ++i) Append(&buf_, r.deck.euler_rad[i]);
  Append(&buf_, r.hlc_residual_Nm);
  buf_.back() = '\n';
  if (buf_.size() > (1 << 16) - 1024) {
    std::fwrite(buf_.data(), 1, buf_.size(), f_);
    buf_.clear();
  }
}

bool CsvTrajectoryWriter::Commit() {
  const bool ok = std::fwrite(buf_.data(), 1, buf_.size(), f_) == buf_.size() &&
                  std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok) {
    std::remove(tmp_path_.c_str());
    return false;
  }
  return std::rename(tmp_path_.c_str(), final_path_.c_str()) == 0;
}

bool WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".partial";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    return false;
  }
  return std::rename(tmp.c_str(), path.c_str()) == 0;
}

}  // namespace tl
