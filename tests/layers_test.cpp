// The renderer's layers include downwards only:
//   core < scene < accel < lighting < shading < render < oiio < cli
// (docs/architecture.md). Each folder of renderer/ is one layer; a file may
// include its own layer and those below it, never one above.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

const std::vector<std::string> layers = {"core", "scene", "accel", "lighting", "shading", "render", "oiio", "cli"};

int rank_of(const std::string& layer) {
    for (std::size_t i = 0; i < layers.size(); ++i)
        if (layers[i] == layer) return int(i);
    return -1;
}

struct Include {
    std::string file;  // relative to renderer/
    int line;
    std::string target;  // as written, e.g. "lighting/light_sample.h"
};

std::vector<Include> includes_of(const fs::path& root) {
    std::vector<Include> out;
    const std::regex quoted(R"(^\s*#\s*include\s*"([^"]+)\")");
    for (const auto& entry : fs::recursive_directory_iterator(root)) {
        const std::string ext = entry.path().extension().string();
        if (ext != ".h" && ext != ".cpp") continue;
        std::ifstream in(entry.path());
        std::string text;
        int n = 0;
        while (std::getline(in, text)) {
            ++n;
            std::smatch m;
            if (std::regex_search(text, m, quoted))
                out.push_back({fs::relative(entry.path(), root).generic_string(), n, m[1]});
        }
    }
    return out;
}

std::string layer_of(const std::string& path) { return path.substr(0, path.find('/')); }

TEST(Layers, EveryFolderOfTheRendererIsALayer) {
    const fs::path root = fs::path(GLANZ_SOURCE_DIR) / "renderer";
    int folders = 0;
    for (const auto& entry : fs::directory_iterator(root)) {
        if (!entry.is_directory()) continue;
        ++folders;
        EXPECT_GE(rank_of(entry.path().filename().string()), 0)
            << entry.path().filename() << " is not in the layer list of docs/architecture.md";
    }
    EXPECT_EQ(folders, int(layers.size()));
}

TEST(Layers, IncludesGoDownwardsOnly) {
    const std::vector<Include> all = includes_of(fs::path(GLANZ_SOURCE_DIR) / "renderer");
    ASSERT_GT(all.size(), 100u);  // the parser found the includes at all
    std::map<std::string, int> seen;
    for (const Include& inc : all) {
        const int from = rank_of(layer_of(inc.file)), to = rank_of(layer_of(inc.target));
        ASSERT_GE(from, 0) << inc.file;
        ASSERT_GE(to, 0) << inc.file << ":" << inc.line << " includes \"" << inc.target
                         << "\", which names no layer (write includes from renderer/)";
        EXPECT_LE(to, from) << inc.file << ":" << inc.line << " (layer " << layer_of(inc.file)
                            << ") includes \"" << inc.target << "\" from the higher layer " << layer_of(inc.target);
        ++seen[layer_of(inc.target)];
    }
    // Each layer is used by some file: a typo in the list above would
    // otherwise make the test pass vacuously for that layer.
    for (const std::string& l : layers) {
        if (l != "cli") {
            EXPECT_GT(seen[l], 0) << l;
        }
    }
}

}  // namespace
