// How far the reference's default surface samples (a widened binary32 G-buffer rasterised by OpenGL, shared
// with the simulator and the executor) take it from its independent ones (the analytic ray caster): every
// corpus test is shaded both ways and compared pixel by pixel, and the agreement is reported per geometry
// (issue 15, "Independence"). Nightly: it shades the whole corpus twice.
//
// What the comparison can and cannot say. The two differ on purpose at silhouettes (a tessellated outline
// against the exact one) and by the tessellation's normal and position error inside, so agreement is a
// fraction, not a bound. The floor asserted is argued from the geometry, not from this code's output:
// - a silhouette pixel disagrees only where its centre lies between a facet's chord and the true outline. The
//   curved shapes have 96 segments × 48 rings (core/scene/geometry.h), facets at most 3.75° wide, so on an
//   outline of radius R ≤ 16 pixels (the corpus's 32×32 views) the band is R·(1 − cos 1.875°) < 0.01 pixel
//   wide; over the at most ~2·π·32 pixels of a torus's two outlines that is about 2 pixel centres an image,
//   0.2 % of 1024;
// - inside, a shading difference above 0.05 needs a normal off by more than ~3° (diffuse's derivative is at
//   most 1 per radian); the interpolated normals of 3.75° facets are off by far less, so only pixels where a
//   texture edge or a high specular exponent amplifies the position and normal error can differ.
// So at least 98 % of every geometry's pixels agree within 0.05 unless one side's surface samples are wrong:
// torus normals turned inward (a scratch build, session 5) give 94.25 % on the torus and fail here.
// Measured (session 5): sphere 99.90 %, torus 99.99 %, cylinder, cube, plane and quad 100 % within 0.05.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "conformance/runner/case_runner.h"
#include "conformance/runner/corpus_index.h"
#include "core/gl/offscreen_context.h"
#include "core/testfile/test_file.h"
#include "refrender/reference_render.h"

namespace mpshade {
namespace {

struct GeometryAgreement {
  int tests = 0;
  long long pixels = 0;
  long long within_thousandth = 0;  // every channel within 1e-3
  long long within_twentieth = 0;   // every channel within 0.05
  std::vector<double> max_abs;      // per test
};

TEST(RayCastAgreement, EveryCorpusTestPerGeometry) {
  gl::OffscreenContext context;
  conformance::CorpusListing corpus = conformance::list_corpus("corpus");
  ASSERT_TRUE(corpus.errors.empty()) << corpus.errors.front();
  ASSERT_GT(corpus.entries.size(), 2000u);  // the corpus of docs/ARCHITECTURE.md: 2157 tests
  std::map<std::string, GeometryAgreement> by_geometry;
  int unrendered = 0;
  for (const conformance::CorpusEntry& entry : corpus.entries) {
    auto read = testfile::read_test_file(entry.path);
    ASSERT_TRUE(std::holds_alternative<testfile::TestFile>(read)) << entry.path;
    const testfile::TestFile& test = std::get<testfile::TestFile>(read);
    const scene::SceneRequest request = testfile::scene_request(test);
    reference::ReferenceSettings gbuffer, ray_cast;
    ray_cast.ray_cast = true;
    auto sampled = reference::render_reference(request, gbuffer, conformance::builtin_textures_only());
    auto cast = reference::render_reference(request, ray_cast, conformance::builtin_textures_only());
    auto* from_gbuffer = std::get_if<reference::ReferenceRendering>(&sampled);
    auto* from_rays = std::get_if<reference::ReferenceRendering>(&cast);
    // A test the reference refuses (an error expected) is refused both ways.
    ASSERT_EQ(from_gbuffer == nullptr, from_rays == nullptr) << entry.id;
    if (!from_gbuffer) {
      ++unrendered;
      continue;
    }
    GeometryAgreement& agreement = by_geometry[test.geometry];
    ++agreement.tests;
    double worst = 0;
    const auto& a = from_gbuffer->rendering.pixels;
    const auto& b = from_rays->rendering.pixels;
    ASSERT_EQ(a.size(), b.size()) << entry.id;
    for (std::size_t i = 0; i < a.size(); ++i) {
      double difference = 0;
      for (std::size_t c = 0; c < 4; ++c) {
        const double d = std::fabs(a[i][c] - b[i][c]);
        // A non-finite value on one side only is a full disagreement; on both, agreement.
        difference = std::max(difference, std::isnan(d) ? (std::isnan(a[i][c]) == std::isnan(b[i][c]) ? 0.0 : 1e30)
                                                        : (std::isinf(d) ? 1e30 : d));
      }
      ++agreement.pixels;
      agreement.within_thousandth += difference <= 1e-3;
      agreement.within_twentieth += difference <= 0.05;
      worst = std::max(worst, difference);
    }
    agreement.max_abs.push_back(worst);
  }
  std::printf("%-10s %6s %10s %10s %10s %12s\n", "geometry", "tests", "pixels", "≤1e-3", "≤0.05", "median max|Δ|");
  for (auto& [geometry, agreement] : by_geometry) {
    std::sort(agreement.max_abs.begin(), agreement.max_abs.end());
    const double pixels = static_cast<double>(agreement.pixels);
    std::printf("%-10s %6d %10lld %9.2f%% %9.2f%% %12.3g\n", geometry.c_str(), agreement.tests, agreement.pixels,
                100 * agreement.within_thousandth / pixels, 100 * agreement.within_twentieth / pixels,
                agreement.max_abs[agreement.max_abs.size() / 2]);
    EXPECT_GE(agreement.within_twentieth / pixels, 0.98) << geometry;
  }
  std::printf("%d tests the reference refuses (both ways)\n", unrendered);
}

}  // namespace
}  // namespace mpshade
