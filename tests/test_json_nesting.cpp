// Deeply nested JSON: tinygltf recurses once per level and used to overflow the stack (a segfault)
// on 20,000 levels of "extras". Every loader now stops at max_json_depth with one line naming the
// file and the position of the first bracket too deep.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "scene/gltf_import.h"
#include "scene/json_nesting.h"
#include "scene/scene_file.h"

namespace {

namespace fs = std::filesystem;

std::string nested_arrays(std::size_t depth) { return std::string(depth, '[') + std::string(depth, ']'); }

// The smallest glTF: an asset with no meshes, with `extras` spliced in as text.
std::string gltf_with_extras(const std::string& extras) {
    return R"({"asset": {"version": "2.0"}, "extras": )" + extras + "}";
}

// Column of the bracket that opens level max_json_depth + 1 in gltf_with_extras(nested_arrays(n)).
std::size_t first_too_deep_column() { return gltf_with_extras("").size() - 1 + scene::max_json_depth; }

std::string glb_with_json(std::string json) {
    while (json.size() % 4 != 0) json += ' ';
    std::string out = "glTF";
    auto u32 = [&](std::uint32_t v) {
        char b[4];
        std::memcpy(b, &v, 4);
        out.append(b, 4);
    };
    u32(2);
    u32(std::uint32_t(20 + json.size()));
    u32(std::uint32_t(json.size()));
    u32(0x4E4F534Au);  // "JSON"
    return out + json;
}

class JsonNesting : public ::testing::Test {
protected:
    void SetUp() override {
        const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
        dir = fs::temp_directory_path() / ("shadelab_nesting_" + name + "_" + std::to_string(::getpid()));
        fs::remove_all(dir);
        fs::create_directories(dir);
    }
    void TearDown() override {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
    std::string write(const std::string& name, const std::string& text) const {
        const fs::path path = dir / name;
        std::ofstream(path, std::ios::binary) << text;
        return path.string();
    }
    fs::path dir;
};

// The message of the SceneError that `load` throws, or a failure naming what happened instead.
template <typename F>
std::string error_of(F load) {
    try {
        load();
    } catch (const scene::SceneError& e) {
        return e.what();
    }
    ADD_FAILURE() << "loaded without an error";
    return "";
}

TEST_F(JsonNesting, GltfExtras20000DeepIsAnErrorWithItsPosition) {
    const std::string path = write("deep.gltf", gltf_with_extras(nested_arrays(20000)));
    const std::string msg = error_of([&] { scene::import_gltf(path); });
    EXPECT_EQ(msg, path + ": line 1, column " + std::to_string(first_too_deep_column()) +
                       ": arrays and objects nest deeper than 256 levels");
}

TEST_F(JsonNesting, GltfAtTheLimitLoads) {
    // The top-level object is level 1, so extras may nest max_json_depth - 1 arrays.
    const std::string path = write("limit.gltf", gltf_with_extras(nested_arrays(scene::max_json_depth - 1)));
    EXPECT_NO_THROW(scene::import_gltf(path));
    const std::string over = write("over.gltf", gltf_with_extras(nested_arrays(scene::max_json_depth)));
    EXPECT_NE(error_of([&] { scene::import_gltf(over); }).find("nest deeper than 256 levels"), std::string::npos);
}

TEST_F(JsonNesting, BracketsInStringsDoNotCount) {
    // Escaped quotes and backslashes must not end the string early: all of this is one string.
    const std::string text = "\"\\\\\\\"" + std::string(1000, '[') + "\\\"{{{\"";
    const std::string path = write("strings.gltf", gltf_with_extras(text));
    EXPECT_NO_THROW(scene::import_gltf(path));
}

TEST_F(JsonNesting, GlbJsonChunkIsChecked) {
    const std::string path = write("deep.glb", glb_with_json(gltf_with_extras(nested_arrays(20000))));
    const std::string msg = error_of([&] { scene::import_gltf(path); });
    EXPECT_EQ(msg, path + ": GLB JSON chunk, line 1, column " + std::to_string(first_too_deep_column()) +
                       ": arrays and objects nest deeper than 256 levels");
}

// The scene file and the key that named the glTF, then the glTF's own error.
TEST_F(JsonNesting, SceneFileGltfKeyReportsTheSceneKeyAndTheGltfFile) {
    const std::string gltf = write("deep.gltf", gltf_with_extras(nested_arrays(20000)));
    const std::string scene_path = write("scene.json", R"({"gltf": "deep.gltf"})");
    const std::string msg = error_of([&] { scene::load_scene_file(scene_path); });
    EXPECT_EQ(msg.rfind(scene_path + ": gltf: " + gltf + ": line 1, column ", 0), 0u) << msg;
}

TEST_F(JsonNesting, SceneJsonIsCheckedWithLineAndColumn) {
    const std::string path = write("deep.json", "{\n  \"objects\": " + nested_arrays(20000) + "\n}\n");
    const std::string msg = error_of([&] { scene::load_scene_file(path); });
    // Line 2: "  \"objects\": " is 13 characters; the top-level object is level 1.
    EXPECT_EQ(msg, path + ": line 2, column " + std::to_string(13 + scene::max_json_depth) +
                       ": arrays and objects nest deeper than 256 levels");
}

}  // namespace
