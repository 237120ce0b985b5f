// Cameras: pinhole (perspective) and orthographic, generating one ray per pixel.
#pragma once

#include "math/vec3.h"

namespace felt {

struct Ray {
  Vec3 origin, direction;  // direction is unit length
};

class Camera {
 public:
  // Pinhole at `eye` looking at `look_at`; `fov_degrees` is the vertical field of view.
  static Camera perspective(const Vec3& eye, const Vec3& look_at, const Vec3& up, float fov_degrees, int width,
                            int height);
  // Parallel rays along eye -> look_at; `view_height` is the world height of the image.
  static Camera orthographic(const Vec3& eye, const Vec3& look_at, const Vec3& up, float view_height, int width,
                             int height);

  // The ray through image position (x, y) in pixels, (0, 0) the top-left corner.
  Ray ray(float x, float y) const;
  int width() const { return width_; }
  int height() const { return height_; }
  Camera resized(int width, int height) const;

 private:
  Vec3 eye_, forward_, right_, up_;
  float scale_ = 1;  // tan(fov/2) for perspective, half the view height for orthographic
  bool ortho_ = false;
  int width_ = 1, height_ = 1;
};

}  // namespace felt
