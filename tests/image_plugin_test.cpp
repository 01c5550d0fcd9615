// The image plugin (core/image_plugin.h) as the glanz executable uses it:
// glanz links no OpenImageIO and does not load it to print its usage, read
// a scene or write a PNG or an EXR (nor OpenEXR, but for an EXR); a glanz
// without its plugin still starts, writes PNGs and fails a TIFF with exit 2
// naming the plugin; and an InputError thrown inside the plugin reaches the
// user as one.
#include "test_util.h"

#include <gtest/gtest.h>

#include <elf.h>

#include <cstring>
#include <string>
#include <vector>

using namespace glanz;
using namespace glanz::test;

namespace {

const char* scene_text = R"({
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 40},
  "image": {"width": 16, "height": 12},
  "materials": {"white": {"diffuse": 0.8}},
  "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1, "exact": true, "material": "white"}],
  "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 20}]
})";

void expect_contains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "no \"" << part << "\" in: " << text;
}

// The DT_NEEDED entries of an ELF64 file (the libraries the dynamic loader
// loads with it), read from its program headers as the loader reads them.
std::vector<std::string> needed_libraries(const fs::path& file) {
    const std::string bytes = read_bytes(file);
    auto at = [&](std::uint64_t offset, std::size_t size) {
        if (offset > bytes.size() || size > bytes.size() - offset) throw std::runtime_error(file.string() + ": truncated ELF");
        return bytes.data() + offset;
    };
    Elf64_Ehdr eh;
    std::memcpy(&eh, at(0, sizeof eh), sizeof eh);
    if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0 || eh.e_ident[EI_CLASS] != ELFCLASS64)
        throw std::runtime_error(file.string() + ": not an ELF64 file");
    std::vector<Elf64_Phdr> ph(eh.e_phnum);
    for (std::size_t i = 0; i < ph.size(); ++i)
        std::memcpy(&ph[i], at(eh.e_phoff + i * eh.e_phentsize, sizeof(Elf64_Phdr)), sizeof(Elf64_Phdr));
    // DT_STRTAB is an address: the file offset is that of the PT_LOAD holding it.
    auto offset_of = [&](std::uint64_t vaddr) -> std::uint64_t {
        for (const Elf64_Phdr& p : ph)
            if (p.p_type == PT_LOAD && vaddr >= p.p_vaddr && vaddr < p.p_vaddr + p.p_filesz) return vaddr - p.p_vaddr + p.p_offset;
        throw std::runtime_error(file.string() + ": address outside the loaded segments");
    };
    std::vector<std::uint64_t> names;
    std::uint64_t strtab = 0;
    for (const Elf64_Phdr& p : ph) {
        if (p.p_type != PT_DYNAMIC) continue;
        for (std::uint64_t k = 0; k + sizeof(Elf64_Dyn) <= p.p_filesz; k += sizeof(Elf64_Dyn)) {
            Elf64_Dyn d;
            std::memcpy(&d, at(p.p_offset + k, sizeof d), sizeof d);
            if (d.d_tag == DT_NULL) break;
            if (d.d_tag == DT_NEEDED) names.push_back(d.d_un.d_val);
            if (d.d_tag == DT_STRTAB) strtab = d.d_un.d_ptr;
        }
    }
    std::vector<std::string> out;
    if (names.empty()) return out;
    const std::uint64_t base = offset_of(strtab);
    for (const std::uint64_t n : names) out.emplace_back(at(base + n, 1));
    return out;
}

bool any_starts_with(const std::vector<std::string>& v, const std::string& prefix) {
    for (const std::string& s : v)
        if (s.rfind(prefix, 0) == 0) return true;
    return false;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
    return s;
}

const fs::path plugin_beside_glanz = fs::path(GLANZ_EXE).parent_path() / "glanz_oiio.so";
const fs::path exr_plugin_beside_glanz = fs::path(GLANZ_EXE).parent_path() / "glanz_exr.so";

}  // namespace

TEST(ImagePlugin, GlanzDoesNotLinkOpenImageIO) {
    const std::vector<std::string> glanz = needed_libraries(GLANZ_EXE);
    // The reader reads: every C++ program needs these.
    EXPECT_TRUE(any_starts_with(glanz, "libc.so")) << joined(glanz);
    EXPECT_TRUE(any_starts_with(glanz, "libstdc++.so")) << joined(glanz);
    EXPECT_FALSE(any_starts_with(glanz, "libOpenImageIO")) << joined(glanz);
    // Nor OpenEXR, whose libraries would cost every start-up too.
    EXPECT_FALSE(any_starts_with(glanz, "libOpenEXR")) << joined(glanz);
    EXPECT_FALSE(any_starts_with(glanz, "libIex")) << joined(glanz);
    // And the plugin is where OpenImageIO went.
    const std::vector<std::string> plugin = needed_libraries(plugin_beside_glanz);
    EXPECT_TRUE(any_starts_with(plugin, "libOpenImageIO.so")) << joined(plugin);
    // The EXR encoder's plugin (render/exr_file.h) has OpenEXR and no OpenImageIO.
    const std::vector<std::string> exr = needed_libraries(exr_plugin_beside_glanz);
    EXPECT_TRUE(any_starts_with(exr, "libOpenEXR-")) << joined(exr);
    EXPECT_FALSE(any_starts_with(exr, "libOpenImageIO")) << joined(exr);
}

TEST(ImagePlugin, HelpAndInfoDoNotLoadOpenImageIO) {
    const TempDir dir;
    write_text(dir / "scene.json", scene_text);
    // LD_DEBUG=files makes the dynamic loader name every object it loads
    // (on stderr), dlopen'ed ones too.
    // PNG is written without the plugin (render/png_file.h).
    for (const std::string& args : {std::string("--help"), "info " + quoted(dir / "scene.json"),
                                    "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.png") + " --quiet"}) {
        const CliResult r = run_program(GLANZ_EXE, args, "LD_DEBUG=files");
        ASSERT_EQ(r.exit_code, 0) << args << ": " << r.err;
        expect_contains(r.err, "libembree3");  // what the loader reports is seen
        EXPECT_EQ(r.err.find("OpenImageIO"), std::string::npos) << args;
        EXPECT_EQ(r.err.find("glanz_oiio"), std::string::npos) << args;
        // Nor OpenEXR: only an EXR needs it.
        EXPECT_EQ(r.err.find("glanz_exr"), std::string::npos) << args;
        EXPECT_EQ(r.err.find("libOpenEXR"), std::string::npos) << args;
    }
    // EXR is written through OpenEXR in its own plugin (render/exr_file.h),
    // without OpenImageIO, and the file is there.
    {
        const std::string args = "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.exr") + " --quiet";
        const CliResult r = run_program(GLANZ_EXE, args, "LD_DEBUG=files");
        ASSERT_EQ(r.exit_code, 0) << r.err;
        expect_contains(r.err, exr_plugin_beside_glanz.string());
        expect_contains(r.err, "libOpenEXR-");
        EXPECT_EQ(r.err.find("OpenImageIO"), std::string::npos);
        EXPECT_EQ(r.err.find("glanz_oiio"), std::string::npos);
        EXPECT_GT(fs::file_size(dir / "out.exr"), 1000u);
    }
    // A TIFF loads the plugin, and the plugin OpenImageIO.
    const CliResult r =
        run_program(GLANZ_EXE, "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.tif") + " --quiet", "LD_DEBUG=files");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.err, "glanz_oiio.so");
    expect_contains(r.err, "libOpenImageIO.so");
}

TEST(ImagePlugin, GlanzWithoutItsPluginStartsAndRefusesToWriteImages) {
    const TempDir dir;
    const fs::path exe = dir / "glanz", plugin = dir / "glanz_oiio.so";
    fs::copy_file(GLANZ_EXE, exe);
    write_text(dir / "scene.json", scene_text);
    ASSERT_FALSE(fs::exists(plugin));

    CliResult r = run_program(exe, "--help");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, "glanz render");
    r = run_program(exe, "info " + quoted(dir / "scene.json"));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.out, "16x12");

    // PNG needs no plugin (render/png_file.h); TIFF does.
    r = run_program(exe, "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "out.png"));
    const std::string render = "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.tif") + " --quiet";
    r = run_program(exe, render);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, plugin.string());
    EXPECT_FALSE(fs::exists(dir / "out.tif"));

    // Not a shared library: the same, with the loader's reason.
    write_text(plugin, "not a shared library");
    r = run_program(exe, render);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, plugin.string());
    EXPECT_FALSE(fs::exists(dir / "out.tif"));

    // Found beside the copy, not where glanz was built.
    fs::remove(plugin);
    fs::copy_file(plugin_beside_glanz, plugin);
    r = run_program(exe, render);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "out.tif"));
}

TEST(ImagePlugin, InputErrorsFromInsideThePluginExitTwo) {
    const TempDir dir;
    write_text(dir / "scene.json", scene_text);
    const fs::path png = dir / "out.png";
    ASSERT_EQ(run_program(GLANZ_EXE, "render " + quoted(dir / "scene.json") + " -o " + quoted(png) + " --quiet").exit_code, 0);

    // compare's reader fails inside the plugin (oiio/compare.cpp).
    write_text(dir / "text.png", "not an image");
    CliResult r = run_program(GLANZ_EXE, "compare " + quoted(png) + " " + quoted(dir / "text.png"));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, (dir / "text.png").string() + ": cannot read the image");

    // A texture whose header reads (the load-time check passes) but whose
    // pixels are cut off: the plugin's TextureSampler::add throws. The last
    // 24 bytes are IEND (12) and the end of the pixels (IDAT).
    const std::string bytes = read_bytes(png);
    ASSERT_GT(bytes.size(), 100u);
    {
        std::ofstream cut(dir / "cut.png", std::ios::binary);
        cut.write(bytes.data(), std::streamsize(bytes.size() - 24));
    }
    write_text(dir / "textured.json", R"({
      "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 40},
      "image": {"width": 16, "height": 12},
      "materials": {"wood": {"diffuse": 0.8, "diffuse_texture": "cut.png"}},
      "objects": [{"shape": "quad", "corner": [-1, -1, 0], "edge1": [2, 0, 0], "edge2": [0, 2, 0], "material": "wood"}],
      "lights": [{"type": "point", "position": [2, 4, 3], "intensity": 20}]
    })");
    r = run_program(GLANZ_EXE, "render " + quoted(dir / "textured.json") + " -o " + quoted(dir / "t.png") + " --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "material wood: cannot read its diffuse texture");
    expect_contains(r.err, "cut.png");
}

// The EXR plugin is looked for beside glanz (else where it was built): one
// there that is broken is an InputError naming it, and no file is written.
TEST(ImagePlugin, BrokenExrPluginBesideGlanzExitsTwo) {
    const TempDir dir;
    const fs::path exe = dir / "glanz", plugin = dir / "glanz_exr.so";
    fs::copy_file(GLANZ_EXE, exe);
    write_text(dir / "scene.json", scene_text);
    const std::string render = "render " + quoted(dir / "scene.json") + " -o " + quoted(dir / "out.exr") + " --quiet";
    write_text(plugin, "not a shared library");
    CliResult r = run_program(exe, render);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_contains(r.err, "cannot load glanz's EXR plugin " + plugin.string());
    EXPECT_FALSE(fs::exists(dir / "out.exr"));

    // A real one beside the copy is the one loaded.
    fs::remove(plugin);
    fs::copy_file(exr_plugin_beside_glanz, plugin);
    r = run_program(exe, render, "LD_DEBUG=files");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    expect_contains(r.err, "file=" + plugin.string());
    EXPECT_TRUE(fs::exists(dir / "out.exr"));
}
