// One POV-Ray cross-check: both renderings, the flat region and the comparison (povray_crosscheck.h).
#include "conformance/povray/povray_crosscheck.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <stdexcept>

#include "conformance/metrics/flip.h"
#include "conformance/metrics/heatmap.h"
#include "conformance/metrics/statistics.h"
#include "core/image/image_io.h"
#include "core/lang/frontend.h"
#include "core/textures/texture_files.h"
#include "refrender/format_emulation.h"
#include "refrender/interpreter.h"
#include "refrender/povray/pov_runner.h"
#include "refrender/surface_samples.h"

namespace mpshade::povray_crosscheck {

namespace fs = std::filesystem;
using Base = SurfaceMaterial::Base;

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

std::string grey(double value) {
  std::string v = number(value);
  return "color(" + v + ", " + v + ", " + v + ", 1)";
}

// The ISL texture name of an image-map material: not the built-in's own name, so that the interpreter
// reads the file POV-Ray reads rather than resolving the built-in first.
std::string image_map_texture_name(const SurfaceMaterial& material) { return material.image_builtin + "_map"; }

std::string base_expression(const SurfaceMaterial& material) {
  switch (material.base) {
    case Base::constant:
      return "color(" + number(material.colour.x) + ", " + number(material.colour.y) + ", " +
             number(material.colour.z) + ", 1)";
    case Base::checker: return "texture(\"checker\")";
    case Base::image_map: return "texture(\"" + image_map_texture_name(material) + "\")";
  }
  return {};
}

// The built-in texture as an image file's picture: top row first, where the texture's rows are bottom first.
// Every texel is rounded to a binary16 value first, because POV-Ray reads OpenEXR through the half-float
// RGBA interface (texels of 0.8 became 0.7998: 4.4e-4 measured on plane_image_map_bilinear_perspective);
// values binary16 holds exactly reach both renderers unchanged, so the file means the same to both.
image::Image texture_as_image(const scene::TextureImage& texture) {
  image::Image picture(texture.width, texture.height);
  auto half = [](float value) { return static_cast<float>(reference::binary16_toward_zero(value)); };
  for (int row = 0; row < texture.height; ++row)
    for (int column = 0; column < texture.width; ++column) {
      const scene::Texel& texel = texture.at(column, row);
      picture.at(column, texture.height - 1 - row) = {half(texel[0]), half(texel[1]), half(texel[2]), half(texel[3])};
    }
  return picture;
}

// The reference's textures: files in the work folder (and built-ins), with the nearest-texel filter for
// the textures POV-Ray samples without interpolation (its checker pattern, non-interpolated image maps).
scene::TextureResolver reference_textures(const std::vector<SurfaceMaterial>& materials, const fs::path& folder) {
  std::set<std::string> nearest, bilinear;
  for (const SurfaceMaterial& material : materials) {
    if (material.base == Base::checker) nearest.insert("checker");
    if (material.base == Base::image_map)
      (material.bilinear ? bilinear : nearest).insert(image_map_texture_name(material));
  }
  for (const std::string& name : nearest)
    if (bilinear.count(name) != 0)
      throw std::invalid_argument("texture " + name + " is used both nearest and bilinear in one scene");
  scene::TextureResolver files = textures::texture_resolver(folder.string());
  return [files, nearest](const std::string& name) {
    std::optional<scene::TextureImage> texture = files(name);
    if (texture && nearest.count(name) != 0) texture->filter = scene::TextureFilter::nearest;
    return texture;
  };
}

image::Image reference_rendering(const CrossCheckCase& cross_check, const std::vector<std::string>& sources,
                                 const fs::path& folder, std::vector<int>& object_index) {
  std::vector<std::unique_ptr<lang::FrontEndResult>> checked;
  reference::ObjectShaders shaders;
  lang::FrontEndOptions options;
  options.dialect = lang::Dialect::isl;
  for (size_t i = 0; i < sources.size(); ++i) {
    std::string name = cross_check.name + "_object" + std::to_string(i) + ".isl";
    checked.push_back(std::make_unique<lang::FrontEndResult>(lang::parse_and_check_source(name, sources[i], options)));
    if (!checked.back()->ok())
      throw std::runtime_error("the ISL shader of " + name + " does not check:\n" +
                               checked.back()->diagnostics->render_all());
    shaders.push_back({&*checked.back()->program});
  }
  reference::SurfaceSamples samples = reference::ray_cast_samples(cross_check.scene);
  object_index = samples.object_index;
  reference::Rendering rendering =
      reference::interpret(cross_check.scene, shaders, samples, reference_textures(cross_check.materials, folder));
  return rendering.to_image();
}

bool covered_in_povray(const image::Image& povray, int x, int y) { return povray.at(x, y).a > 0.5f; }

Comparison compare(const CrossCheckRun& run, const std::vector<int>& object_index) {
  const image::Image& reference = run.reference;
  const image::Image& povray = run.povray;
  int width = reference.width(), height = reference.height();
  Comparison result;
  result.mean_flip =
      metrics::summarize(metrics::ldr_flip(metrics::display_linear(reference), metrics::display_linear(povray))).mean;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      bool reference_covered = object_index[static_cast<size_t>(height - 1 - y) * width + x] >= 0;
      if (reference_covered != covered_in_povray(povray, x, y)) ++result.coverage_differences;
      if (!run.flat[static_cast<size_t>(y) * width + x]) continue;
      ++result.flat_pixels;
      const image::Rgba &r = reference.at(x, y), &p = povray.at(x, y);
      for (double difference : {r.r - p.r, r.g - p.g, r.b - p.b})
        if (!(std::abs(difference) <= result.flat_max_abs)) {  // a NaN difference is the maximum too
          result.flat_max_abs = std::isnan(difference) ? INFINITY : std::abs(difference);
          result.flat_max_x = x;
          result.flat_max_y = y;
        }
    }
  return result;
}

std::vector<bool> flat_pixels(const image::Image& povray, const std::vector<int>& object_index) {
  int width = povray.width(), height = povray.height();
  // object_index is bottom row first (the samples' order); the images are top row first.
  auto object_at = [&](int x, int y) { return object_index[static_cast<size_t>(height - 1 - y) * width + x]; };
  std::vector<bool> flat(static_cast<size_t>(width) * height, false);
  for (int y = 1; y + 1 < height; ++y)
    for (int x = 1; x + 1 < width; ++x) {
      int object = object_at(x, y);
      bool inside = object >= 0;
      for (int dy = -1; dy <= 1 && inside; ++dy)
        for (int dx = -1; dx <= 1 && inside; ++dx)
          inside = object_at(x + dx, y + dy) == object && covered_in_povray(povray, x + dx, y + dy);
      flat[static_cast<size_t>(y) * width + x] = inside;
    }
  return flat;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace

std::string image_map_file_name(const SurfaceMaterial& material) {
  return material.base == Base::image_map ? image_map_texture_name(material) + ".exr" : std::string();
}

std::string isl_surface_source(const SurfaceMaterial& material, const std::string& shader_name) {
  // isl clamps every FB write to [0, 1]; the scenes keep every partial sum below 1, where POV-Ray (which
  // does not clamp before its output) gives the same value.
  std::string s = "surface " + shader_name + "()\n{\n  varying color base;\n  varying color lit;\n";
  s += "  FB = " + base_expression(material) + ";\n  base = FB;\n";
  s += "  FB = ambient();\n  FB *= " + grey(material.ambient) + ";\n  lit = FB;\n";
  s += "  FB = diffuse();\n  FB *= " + grey(material.diffuse) + ";\n  FB += lit;\n  FB *= base;\n";
  if (material.specular != 0) {
    s += "  lit = FB;\n  FB = specular(" + number(material.exponent) + ");\n  FB *= " + grey(material.specular) +
         ";\n  FB += lit;\n";
  }
  return s + "}\n";
}

reference::povray::PovMaterial pov_material(const SurfaceMaterial& material) {
  reference::povray::PovMaterial pov;
  switch (material.base) {
    case Base::constant:
      pov.pigment.kind = reference::povray::PovPigment::Kind::constant;
      pov.pigment.colour = material.colour;
      break;
    case Base::checker:  // the built-in checker: 8 cells per unit of s and t, black where the index sum is even
      pov.pigment.kind = reference::povray::PovPigment::Kind::checker;
      pov.pigment.cells_per_unit = 8;
      pov.pigment.even_colour = {0, 0, 0};
      pov.pigment.odd_colour = {1, 1, 1};
      break;
    case Base::image_map:
      pov.pigment.kind = reference::povray::PovPigment::Kind::image_map;
      pov.pigment.image_file = image_map_file_name(material);
      pov.pigment.bilinear = material.bilinear;
      break;
  }
  pov.finish.ambient = material.ambient;
  pov.finish.diffuse = material.diffuse;
  if (material.phong) {
    pov.finish.phong = material.specular;
    pov.finish.phong_size = material.phong_size;
  } else if (material.specular != 0) {
    pov.finish.specular = material.specular;
    pov.finish.roughness = 1 / material.exponent;
  }
  return pov;
}

CrossCheckRun run_cross_check(const CrossCheckCase& reference_case, const scene::Scene& povray_scene,
                              const fs::path& work_folder) {
  CrossCheckRun run;
  fs::create_directories(work_folder);
  reference::povray::PovRenderRequest request;
  std::vector<reference::povray::PovMaterial> pov_materials;
  for (size_t i = 0; i < reference_case.materials.size(); ++i) {
    const SurfaceMaterial& material = reference_case.materials[i];
    run.isl_sources.push_back(isl_surface_source(material, "object" + std::to_string(i)));
    pov_materials.push_back(pov_material(material));
    if (material.base != Base::image_map) continue;
    std::optional<scene::TextureImage> texture = scene::builtin_texture(material.image_builtin);
    if (!texture) throw std::invalid_argument("no built-in texture named " + material.image_builtin);
    fs::path file = work_folder / image_map_file_name(material);
    image::write_exr(texture_as_image(*texture), file);
    request.input_files.push_back(file);
  }
  std::vector<int> object_index;
  run.reference = reference_rendering(reference_case, run.isl_sources, work_folder, object_index);
  run.pov_scene_text = reference::povray::export_pov_scene(povray_scene, pov_materials);
  request.scene_text = run.pov_scene_text;
  request.width = povray_scene.width;
  request.height = povray_scene.height;
  reference::povray::PovRendering pov = reference::povray::render_with_povray(request);
  run.povray = pov.image;
  run.flat = flat_pixels(run.povray, object_index);
  run.comparison = compare(run, object_index);
  run.comparison.povray_seconds = pov.seconds;
  return run;
}

void write_artefacts(const CrossCheckRun& run, const fs::path& folder) {
  fs::create_directories(folder);
  image::write_exr(run.reference, folder / "reference.exr");
  image::write_exr(run.povray, folder / "povray.exr");
  image::write_png(run.reference, folder / "reference.png");
  image::write_png(run.povray, folder / "povray.png");
  image::write_png(metrics::heatmap_image(
                       metrics::ldr_flip(metrics::display_linear(run.reference), metrics::display_linear(run.povray))),
                   folder / "flip.png");
  write_text(folder / "scene.pov", run.pov_scene_text);
  for (size_t i = 0; i < run.isl_sources.size(); ++i)
    write_text(folder / ("object" + std::to_string(i) + ".isl"), run.isl_sources[i]);
}

std::string describe(const Comparison& comparison, const CrossCheckCase& bounds) {
  char text[400];
  std::snprintf(text, sizeof text,
                "mean FLIP %.5f (bound %g), flat max abs %.3e at (%d, %d) over %ld flat pixels (bound %g), "
                "coverage differs on %ld pixels, povray %.2f s",
                comparison.mean_flip, bounds.flip_bound, comparison.flat_max_abs, comparison.flat_max_x,
                comparison.flat_max_y, comparison.flat_pixels, bounds.flat_abs_bound, comparison.coverage_differences,
                comparison.povray_seconds);
  return text;
}

}  // namespace mpshade::povray_crosscheck
