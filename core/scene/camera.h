// The camera: a perspective look-at camera or an orthographic box, and the matrices it implies.
#pragma once

#include "core/scene/geometry.h"
#include "core/scene/vector_math.h"

namespace mpshade::scene {

enum class Projection { perspective, orthographic };

struct Camera {
  Projection projection = Projection::orthographic;
  Vec3 eye{0, 0, 3};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  // Perspective: the vertical field of view in degrees; the horizontal one follows from the image aspect.
  double field_of_view_degrees = 45;
  // Orthographic: the view-space box [left, right] × [bottom, top]; it is NOT stretched by the image
  // aspect, so the default box [-1, 1]² maps the default quad exactly onto any image size.
  double left = -1, right = 1, bottom = -1, top = 1;
  double near_plane = 0.1, far_plane = 100;
};

// The camera for a geometry when the scene names none: `quad` gets the orthographic box [-1,1]² looking
// down −z from (0, 0, 3), so the quad fills the image with s = 0 at the left edge and t = 0 at the
// bottom; `plane` (the square y = 0, which a camera on the z axis sees edge-on) a 45° perspective camera
// at (0, 4, 3) looking at the origin, which sees nothing but the plane (core/scene/README.md derives
// it); every other geometry a 45° perspective camera at (0, 0, 4) looking at the origin.
Camera default_camera_for(GeometryKind geometry);

// World → view (eye at the origin looking down −z, OpenGL's convention), row-vector form.
Matrix4 view_matrix(const Camera& camera);
// View → clip for an image of width/height `aspect`, row-vector form of OpenGL's glFrustum / glOrtho.
Matrix4 projection_matrix(const Camera& camera, double aspect);

}  // namespace mpshade::scene
