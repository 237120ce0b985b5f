// Camera ray generation.
#include "render/camera.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "util/error.h"

namespace felt {

namespace {

std::string text(const Vec3& v) {
  char s[96];
  std::snprintf(s, sizeof s, "(%g, %g, %g)", double(v.x), double(v.y), double(v.z));
  return s;
}

// Each vector is checked for what it is before the frame is built from them, so the
// message names the real fault (a NaN eye is not "the same as the look-at point").
void check_vector(const Vec3& v, const char* what) {
  // 1e18: the camera's products (a difference's length, a cross product) stay finite.
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z)) ||
      !(std::fabs(v.x) < 1e18f && std::fabs(v.y) < 1e18f && std::fabs(v.z) < 1e18f))
    throw Error(std::string("camera: the ") + what + " " + text(v) + " must be finite and within 1e18 of the origin");
}

void frame(const Vec3& eye, const Vec3& look_at, const Vec3& up, Vec3& f, Vec3& r, Vec3& u) {
  check_vector(eye, "eye");
  check_vector(look_at, "look-at point");
  check_vector(up, "up vector");
  const Vec3 d = look_at - eye;
  if (!(length(d) > 0)) throw Error("camera: eye and look-at point are the same");
  f = normalize(d);
  const Vec3 side = cross(f, up);
  if (!(length(side) > 1e-6f * length(up)) || !(length(up) > 0))
    throw Error("camera: the up vector is parallel to the view direction");
  r = normalize(side);
  u = cross(r, f);
}

void check_size(int width, int height) {
  if (width < 1 || height < 1 || width > 65536 || height > 65536)
    throw Error("camera: image size must be between 1 and 65536 pixels, got " + std::to_string(width) + "x" +
                std::to_string(height));
}

}  // namespace

Camera Camera::perspective(const Vec3& eye, const Vec3& look_at, const Vec3& up, float fov_degrees, int width,
                           int height) {
  if (!(fov_degrees > 0 && fov_degrees < 180)) throw Error("camera: field of view must be between 0 and 180 degrees");
  check_size(width, height);
  Camera c;
  frame(eye, look_at, up, c.forward_, c.right_, c.up_);
  c.eye_ = eye;
  c.scale_ = float(std::tan(double(fov_degrees) * M_PI / 360.0));
  c.width_ = width;
  c.height_ = height;
  return c;
}

Camera Camera::orthographic(const Vec3& eye, const Vec3& look_at, const Vec3& up, float view_height, int width,
                            int height) {
  if (!(view_height > 0)) throw Error("camera: orthographic view height must be positive");
  check_size(width, height);
  Camera c;
  frame(eye, look_at, up, c.forward_, c.right_, c.up_);
  c.eye_ = eye;
  c.scale_ = view_height / 2;
  c.ortho_ = true;
  c.width_ = width;
  c.height_ = height;
  return c;
}

Ray Camera::ray(float x, float y) const {
  const float aspect = float(width_) / float(height_);
  const float u = (2 * x / float(width_) - 1) * aspect * scale_;
  const float v = (1 - 2 * y / float(height_)) * scale_;
  if (ortho_) return {eye_ + right_ * u + up_ * v, forward_};
  return {eye_, normalize(forward_ + right_ * u + up_ * v)};
}

Camera Camera::resized(int width, int height) const {
  check_size(width, height);
  Camera c = *this;
  c.width_ = width;
  c.height_ = height;
  return c;
}

}  // namespace felt
