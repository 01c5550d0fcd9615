// Every image that README.md and docs/ link to is one that
// tools/docs_images.sh makes, and the script makes no image that nothing shows.
#include "test_util.h"

#include <regex>

namespace glanz::test {
namespace {

const fs::path root = fs::path(GLANZ_SOURCE_DIR);

// The images a markdown file links to (`![alt](x.png)` or `[text](x.png)`),
// as paths from the repository's root.
std::set<std::string> image_links(const fs::path& md) {
    static const std::regex link(R"(\]\(([^)\s#]+\.(png|jpg|jpeg|gif|svg))\))", std::regex::icase);
    const std::string text = read_bytes(md);
    std::set<std::string> out;
    for (auto it = std::sregex_iterator(text.begin(), text.end(), link); it != std::sregex_iterator(); ++it) {
        const fs::path target = (md.parent_path() / (*it)[1].str()).lexically_normal();
        out.insert(target.lexically_relative(root).generic_string());
    }
    return out;
}

TEST(DocsImages, EveryLinkedImageIsMadeByTheScript) {
    std::set<std::string> linked = image_links(root / "README.md");
    for (const auto& e : fs::recursive_directory_iterator(root / "docs"))
        if (e.is_regular_file() && e.path().extension() == ".md") linked.merge(image_links(e.path()));
    ASSERT_GT(linked.size(), 20u);  // README's five and the experiments'

    const CliResult r = [] {
        TempDir capture;
        const std::string cmd = "bash " + quoted(root / "tools/docs_images.sh") + " --list >" + quoted(capture / "out");
        CliResult res;
        res.exit_code = std::system(cmd.c_str());
        res.out = read_bytes(capture / "out");
        return res;
    }();
    ASSERT_EQ(r.exit_code, 0);
    std::set<std::string> made;
    std::istringstream lines(r.out);
    for (std::string line; std::getline(lines, line);) {
        if (!line.empty()) {
            EXPECT_TRUE(made.insert(line).second) << line << " listed twice";
        }
    }

    for (const std::string& l : linked) EXPECT_TRUE(made.count(l)) << l << " is shown but not made by tools/docs_images.sh";
    for (const std::string& m : made) EXPECT_TRUE(linked.count(m)) << m << " is made but shown nowhere";
    for (const std::string& m : made) EXPECT_TRUE(fs::exists(root / m)) << m << " is not in the repository";
}

}  // namespace
}  // namespace glanz::test
