// Every sample's EXT_lights_image_based light carries irradianceCoefficients by the
// definition of conventions.md: the file's nine rows against loader/sh9's projection of the
// faces the loader decodes from the same file (the generator computes them with code of its
// own, so this checks both).
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "environment/sh9.h"
#include "loader.h"
#include "test_scenes.h"

namespace gp {
namespace {

std::vector<std::string> litSamples() {
  std::vector<std::string> out = {"samples/worksheet/worksheet.gltf", "samples/nissibeach/nissibeach.gltf",
                                  "samples/rough/rough.gltf", "tests/data/orientation/orientation.gltf"};
  for (const std::string& f : test::pbrSampleFiles()) out.push_back(f);
  return out;
}

// Tolerance, relative to |E_00|: the file rounds to 1e-6 (measured: at most 9e-8), so 1e-5;
// JPEG faces (nissibeach) are decoded by stb_image in the generator and by libjpeg-turbo
// here, whose outputs differ by a level in some texels (measured: 5.7e-4), so 1.5e-3 there.
// A sign flip of any row (the Condon-Shortley phase, an x negation) or a missing band factor
// is off by far more.
TEST(PbrSamples, IrradianceCoefficientsAreTheProjectionOfTheFaces) {
  for (const std::string& rel : litSamples()) {
    const std::string path = std::string(GP_SOURCE_DIR) + "/" + rel;
    Scene scene;
    LoadError e;
    ASSERT_TRUE(loadScene(path, LoadOptions{}, &scene, &e)) << e.message;
    ASSERT_TRUE(scene.environment) << rel;
    const SH9 sh = projectIrradianceSH(scene.environment->faces);
    std::ifstream in(path);
    const nlohmann::json j = nlohmann::json::parse(in);
    const auto& rows = j["extensions"]["EXT_lights_image_based"]["lights"][0]["irradianceCoefficients"];
    ASSERT_EQ(rows.size(), 9u) << rel;
    const double scale = glm::length(sh[0]);
    const double tol = std::string(rel).find("nissibeach") != std::string::npos ? 1.5e-3 : 1e-5;
    double worst = 0.0;
    for (size_t k = 0; k < 9; ++k)
      for (size_t c = 0; c < 3; ++c) {
        const double file = rows[k][c].get<double>();
        EXPECT_NEAR(file, sh[k][c], tol * scale) << rel << " row " << k << " channel " << c;
        worst = std::max(worst, std::abs(file - sh[k][c]) / scale);
      }
    std::printf("%s: largest difference %.2g of |E_00|\n", rel.c_str(), worst);
  }
}

}  // namespace
}  // namespace gp
