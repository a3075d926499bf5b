// The method table (render/method.h) is the one list of methods: the passes each runs, and the
// lists people read (README.md, docs/methods.md, the viewer's keys) say the same as it does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "render/method.h"
#include "viewer/keys.h"

namespace {

std::string read_text(const std::string& relative) {
    std::ifstream in(std::string(SHADELAB_SOURCE_DIR) + "/" + relative);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
    std::string out;
    for (const std::string& item : items) out += (out.empty() ? "" : separator) + item;
    return out;
}

TEST(Methods, NamesKeysAndEnumsAreEachUsedOnce) {
    std::set<std::string> names;
    std::set<char> keys;
    for (const render::MethodInfo& m : render::methods()) {
        EXPECT_TRUE(names.insert(std::string(m.name)).second) << m.name;
        EXPECT_TRUE(keys.insert(m.viewer_key).second) << m.name << ": key " << m.viewer_key;
        EXPECT_TRUE(m.viewer_key >= '1' && m.viewer_key <= '9') << m.name;
        EXPECT_EQ(render::parse_method(m.name), m.method);
        EXPECT_EQ(&render::method_info(m.method), &m);
        EXPECT_FALSE(m.summary.empty()) << m.name;
    }
    EXPECT_EQ(render::methods().front().method, render::Method::deferred) << "the default comes first";
    EXPECT_EQ(render::parse_method("no-such-method"), std::nullopt);
}

// Every pass a method runs, in the order of a frame; culling and the light cut fill tile lists.
TEST(Methods, PassesFollowTheTable) {
    for (const render::MethodInfo& m : render::methods()) {
        const render::MethodPasses& p = m.passes;
        std::vector<std::string> expected;
        for (auto [on, name] : {std::pair{p.gbuffer, "gbuffer"},
                                {p.culling, "culling"},
                                {p.tree_build, "light_tree_build"},
                                {p.light_cut, "light_cut"},
                                {p.lighting, "lighting"},
                                {p.forward_mode >= 0, "forward"}})
            if (on) expected.push_back(name);
        EXPECT_EQ(render::pass_names(m.method), expected) << m.name;
        EXPECT_EQ(render::uses_tile_lists(m.method), p.culling || p.light_cut) << m.name;
        EXPECT_EQ(render::is_deferred(m.method), p.gbuffer) << m.name;
        EXPECT_FALSE(p.gbuffer && p.forward_mode >= 0) << m.name << ": a deferred and a forward pass";
    }
}

// docs/methods.md's table: one row per method, its passes as the renderer runs them.
TEST(Methods, MethodsDocListsEachWithItsPasses) {
    const std::string doc = read_text("docs/methods.md");
    ASSERT_FALSE(doc.empty());
    for (const render::MethodInfo& m : render::methods()) {
        const std::string row = "| `" + std::string(m.name) + "` | ";
        const size_t at = doc.find(row);
        ASSERT_NE(at, std::string::npos) << "docs/methods.md has no row for " << m.name;
        const std::string passes = doc.substr(at + row.size(), doc.find(" |", at + row.size()) - at - row.size());
        if (m.method == render::Method::reference)
            EXPECT_EQ(passes.rfind("gbuffer", 0), 0u) << passes;  // then the CPU model, not a GPU pass
        else
            EXPECT_EQ(passes, joined(render::pass_names(m.method), ", ")) << m.name;
    }
}

// README's --method bullet names each method; its viewer paragraph lists them in key order, as
// the viewer's --help does.
TEST(Methods, ReadmeAndViewerHelpListEachMethod) {
    const std::string readme = read_text("README.md");
    const size_t bullet = readme.find("- `--method`:");
    ASSERT_NE(bullet, std::string::npos);
    const std::string method_bullet = readme.substr(bullet, readme.find("\n- ", bullet + 1) - bullet);
    std::vector<const render::MethodInfo*> by_key;
    for (const render::MethodInfo& m : render::methods()) {
        EXPECT_NE(method_bullet.find("`" + std::string(m.name) + "`"), std::string::npos)
            << "README's --method lacks " << m.name;
        by_key.push_back(&m);
    }
    std::sort(by_key.begin(), by_key.end(), [](auto* a, auto* b) { return a->viewer_key < b->viewer_key; });
    const size_t keys = readme.find(std::string("1-") + by_key.back()->viewer_key + " switch methods live (");
    ASSERT_NE(keys, std::string::npos) << "README's viewer paragraph: no '1-N switch methods live ('";
    size_t at = keys;
    const std::string help = viewer::key_help();
    for (const render::MethodInfo* m : by_key) {
        const size_t next = readme.find(m->name, at);
        EXPECT_NE(next, std::string::npos) << "README's viewer keys: " << m->name << " missing or out of key order";
        at = next;
        EXPECT_NE(help.find(std::string(1, m->viewer_key) + " " + std::string(m->name)), std::string::npos)
            << "view --help: " << m->name;
    }
}

// The viewer's keys are one table (viewer/keys.h): each code and name once, each action once, each
// reached by its code and its script name, --help saying what the table says, no method's key
// taken, and README's viewer paragraph naming every key.
TEST(Methods, ViewerKeysAreOneTable) {
    std::set<int> codes, actions;
    std::set<std::string> names;
    const std::string help = viewer::key_help();
    const std::string readme = read_text("README.md");
    const size_t section = readme.find("## shadelab view");
    ASSERT_NE(section, std::string::npos);
    const std::string paragraph = readme.substr(section, readme.find("\n## ", section + 1) - section);
    for (const viewer::KeyBinding& b : viewer::key_bindings()) {
        EXPECT_TRUE(codes.insert(b.key).second) << b.name;
        if (b.also >= 0) {
            EXPECT_TRUE(codes.insert(b.also).second) << b.name;
        }
        EXPECT_TRUE(names.insert(b.name).second) << b.name;
        EXPECT_TRUE(actions.insert(int(b.action)).second) << b.name;
        EXPECT_EQ(viewer::key_binding(b.key), &b) << b.name;
        if (b.also >= 0) {
            EXPECT_EQ(viewer::key_binding(b.also), &b) << b.name;
        }
        EXPECT_EQ(viewer::key_code(b.name), b.key) << b.name;
        EXPECT_NE(help.find("  " + b.name + ": " + b.help + "\n"), std::string::npos) << "view --help: " << b.name;
        // As a word: the name (HOME, F1), or as prose writes it (Escape).
        std::string prose = b.name;
        std::transform(prose.begin() + 1, prose.end(), prose.begin() + 1, [](unsigned char c) { return std::tolower(c); });
        bool named = false;
        for (const std::string& word : {b.name, prose})
            for (size_t at = paragraph.find(word); at != std::string::npos && !named; at = paragraph.find(word, at + 1))
                named = (at == 0 || !std::isalnum((unsigned char)paragraph[at - 1])) &&
                        (at + word.size() == paragraph.size() || !std::isalnum((unsigned char)paragraph[at + word.size()]));
        EXPECT_TRUE(named) << "README's viewer paragraph does not name the key " << b.name;
    }
    EXPECT_EQ(actions.size(), size_t(viewer::KeyAction::quit) + 1) << "an action without a key";
    for (const render::MethodInfo& m : render::methods())
        EXPECT_EQ(viewer::key_binding(m.viewer_key), nullptr) << m.name << "'s key is taken";
}

}  // namespace
