// The window's drop handler, dependency list and last-good-scene rule, and the file watcher,
// driven directly (Xvfb has no drag source).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "test_files.h"
#include "window/view_document.h"
#include "window/view_watch.h"

namespace fs = std::filesystem;

namespace gp {
namespace {

const std::string kSamples = std::string(GP_SOURCE_DIR) + "/samples";

// A fresh folder under the build tree for one test.
fs::path scratch(const std::string& name) { return gp::test::scratchDir("view-test-tmp", name); }

void writeFile(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

TEST(ViewDrop, ClassifiesSceneFilesFoldersAndOthers) {
  const fs::path dir = scratch("classify");
  writeFile(dir / "Model.GLB", "glTF");
  writeFile(dir / "notes.txt", "x");
  fs::create_directories(dir / "faces");
  const std::string glb = (dir / "Model.GLB").string(), txt = (dir / "notes.txt").string(),
                    faces = (dir / "faces").string();

  DropAction a = classifyDrop({txt, faces, glb});
  EXPECT_EQ(a.kind, DropKind::Scene) << "a scene file wins over a folder, in any case";
  EXPECT_EQ(a.path, glb);
  EXPECT_NE(a.message.find("ignored 2"), std::string::npos) << a.message;

  a = classifyDrop({txt, faces});
  EXPECT_EQ(a.kind, DropKind::Environment);
  EXPECT_EQ(a.path, faces);

  a = classifyDrop({txt});
  EXPECT_EQ(a.kind, DropKind::Rejected);
  EXPECT_NE(a.message.find("notes.txt"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find(".gltf or .glb"), std::string::npos) << a.message;

  a = classifyDrop({(dir / "missing.gltf").string()});
  EXPECT_EQ(a.kind, DropKind::Rejected) << "a path that is not a file is not a scene";
}

TEST(ViewDrop, FolderDropSetsTheEnvironmentAndKeepsTheScene) {
  ViewDocument doc(LoadOptions{});
  const std::string ws = kSamples + "/worksheet/worksheet.gltf";
  ASSERT_TRUE(doc.load(ws, "")) << doc.error();
  ASSERT_TRUE(doc.scene().environment.has_value());
  const std::string own_source = doc.scene().environment->source;

  const std::string beach = kSamples + "/nissibeach";
  ASSERT_TRUE(doc.applyDrop({beach})) << doc.error();
  EXPECT_EQ(doc.path(), ws);
  EXPECT_EQ(doc.env(), beach);
  EXPECT_EQ(doc.scene().file, ws);
  ASSERT_EQ(doc.scene().env_kind, EnvKind::Cube);
  ASSERT_TRUE(doc.scene().environment.has_value());
  EXPECT_EQ(doc.scene().environment->source, beach);
  EXPECT_NE(own_source, beach);
  EXPECT_EQ(doc.loads(), 2);

  // The environment folder's faces are watched too.
  const auto files = doc.watchedFiles();
  EXPECT_TRUE(contains(files, beach + "/nb2_px.jpg"));
  EXPECT_TRUE(contains(files, ws));
}

TEST(ViewDrop, SceneDropLoadsTheFileWithTheCurrentEnvironment) {
  ViewDocument doc(LoadOptions{});
  ASSERT_TRUE(doc.load(kSamples + "/worksheet/worksheet.gltf", "none")) << doc.error();
  const std::string beach = kSamples + "/nissibeach/nissibeach.gltf";
  ASSERT_TRUE(doc.applyDrop({beach})) << doc.error();
  EXPECT_EQ(doc.scene().file, beach);
  EXPECT_EQ(doc.scene().env_kind, EnvKind::None) << "--env none still applies";
}

TEST(ViewDrop, ABadDropKeepsTheLastGoodScene) {
  const fs::path dir = scratch("bad");
  writeFile(dir / "broken.gltf", "{ this is not json");
  fs::create_directories(dir / "empty_env");
  ViewDocument doc(LoadOptions{});
  const std::string ws = kSamples + "/worksheet/worksheet.gltf";
  ASSERT_TRUE(doc.load(ws, "")) << doc.error();
  const Scene* before = &doc.scene();

  EXPECT_FALSE(doc.applyDrop({(dir / "broken.gltf").string()}));
  EXPECT_NE(doc.error().find("broken.gltf"), std::string::npos) << doc.error();
  ASSERT_TRUE(doc.hasScene());
  EXPECT_EQ(&doc.scene(), before) << "the scene on screen is untouched";
  EXPECT_EQ(doc.path(), ws);

  EXPECT_FALSE(doc.applyDrop({(dir / "empty_env").string()}));
  EXPECT_NE(doc.error().find("no face px"), std::string::npos) << doc.error();
  EXPECT_EQ(doc.env(), "") << "the environment is unchanged";
  EXPECT_EQ(&doc.scene(), before);

  EXPECT_FALSE(doc.applyDrop({(dir / "broken.gltf").string() + ".txt"}));
  EXPECT_EQ(&doc.scene(), before);
  EXPECT_EQ(doc.loads(), 1);

  // A good load clears the error; a renderer failure afterwards puts the old scene back.
  ASSERT_TRUE(doc.load(kSamples + "/nissibeach/nissibeach.gltf", ""));
  EXPECT_TRUE(doc.error().empty());
  doc.revert("shader failed");
  EXPECT_EQ(doc.path(), ws);
  EXPECT_EQ(&doc.scene(), before);
  EXPECT_EQ(doc.error(), "shader failed");
}

TEST(ViewDrop, DependenciesListBuffersAndImagesButNotDataUris) {
  const std::string ws = kSamples + "/worksheet/worksheet.gltf";
  const auto deps = sceneDependencies(ws);
  ASSERT_FALSE(deps.empty());
  EXPECT_EQ(deps.front(), ws);
  for (const char* f : {"sphere.bin", "env_px.png", "env_nz.png", "normal_scales.png"})
    EXPECT_TRUE(contains(deps, kSamples + "/worksheet/" + f)) << f;

  const fs::path dir = scratch("deps");
  writeFile(dir / "s.gltf", R"({"asset": {"version": "2.0"},
    "buffers": [{"uri": "data:application/octet-stream;base64,AAAA", "byteLength": 3}],
    "images": [{"uri": "tex/a%20b.png"}, {"uri": "tex/a%20b.png"}, {"bufferView": 0}]})");
  const auto d = sceneDependencies((dir / "s.gltf").string());
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[1], (dir / "tex" / "a b.png").string());
  writeFile(dir / "junk.gltf", "not json");
  EXPECT_EQ(sceneDependencies((dir / "junk.gltf").string()).size(), 1u);
}

TEST(ViewWatch, SeesSavesByRenameAndInPlaceButNotOtherFiles) {
  const fs::path dir = scratch("watch");
  const fs::path scene = dir / "scene.gltf";
  writeFile(scene, "one");
  writeFile(dir / "image.png", "png");
  FileWatcher w;
  std::string err;
  ASSERT_TRUE(w.watch({scene.string(), (dir / "image.png").string()}, &err)) << err;
  EXPECT_FALSE(w.changed());

  writeFile(dir / "unrelated.txt", "x");
  EXPECT_FALSE(w.changed()) << "another file of the folder";

  // An editor's save: write a temporary file, rename it over the scene.
  writeFile(dir / ".scene.gltf.swp", "two");
  fs::rename(dir / ".scene.gltf.swp", scene);
  EXPECT_TRUE(w.changed());
  EXPECT_FALSE(w.changed()) << "events are drained";

  writeFile(dir / "image.png", "png2");  // in place: close after write
  EXPECT_TRUE(w.changed());

  fs::remove(scene);
  EXPECT_TRUE(w.changed());

  ASSERT_TRUE(w.watch({(dir / "image.png").string()}, &err)) << err;
  writeFile(scene, "three");
  EXPECT_FALSE(w.changed()) << "no longer watched";
}

}  // namespace
}  // namespace gp
