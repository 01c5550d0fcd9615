// --set paths: both spellings (lights[1].cutoff and lights.1.cutoff, and
// mixed), appending at index = length, and the errors; the origins that
// make an error name the option.
#include "scene/json_fields.h"
#include "scene/overrides.h"
#include "scene/value_origin.h"

#include <gtest/gtest.h>

using namespace glanz;

namespace {

Json two_lights() {
    return Json::parse(R"({"lights": [{"type": "ambient", "intensity": 0.1},
                                     {"type": "point", "position": [0, 1, 0], "color": [1, 2, 3]}],
                          "materials": {"1": {"diffuse": 0.5}}})");
}

std::string error_of(Json& j, const std::string& assignment) {
    try {
        apply_override(j, assignment);
    } catch (const InputError& e) {
        return e.what();
    }
    return "(no error)";
}

}  // namespace

TEST(Overrides, BothSpellingsReachTheSameValue) {
    for (const char* key : {"lights[1].intensity", "lights.1.intensity"}) {
        Json j = two_lights();
        EXPECT_EQ(apply_override(j, std::string(key) + "=3"), "lights[1].intensity") << key;
        EXPECT_EQ(j["lights"][1]["intensity"], 3) << key;
        EXPECT_EQ(j["lights"].size(), 2u);
    }
    for (const char* key : {"lights[1].position[1]", "lights.1.position.1", "lights[1].position.1", "lights.1.position[1]"}) {
        Json j = two_lights();
        EXPECT_EQ(apply_override(j, std::string(key) + "=7"), "lights[1].position[1]") << key;
        EXPECT_EQ(j["lights"][1]["position"], Json::parse("[0, 7, 0]")) << key;
    }
    // After a dot, digits are a key of an object.
    Json j = two_lights();
    EXPECT_EQ(apply_override(j, "materials.1.diffuse=0.25"), "materials.1.diffuse");
    EXPECT_EQ(j["materials"]["1"]["diffuse"], 0.25);
}

TEST(Overrides, IndexEqualToTheLengthAppends) {
    for (const char* key : {"lights.2", "lights[2]"}) {
        Json j = two_lights();
        EXPECT_EQ(apply_override(j, std::string(key) + R"(={"type": "directional", "direction": [0, -1, 0]})"), "lights[2]");
        ASSERT_EQ(j["lights"].size(), 3u);
        EXPECT_EQ(j["lights"][2]["type"], "directional");
        EXPECT_EQ(j["lights"][1]["type"], "point");
    }
    // Through the new entry to its key: the whole entry is the option's, so
    // an error in it ("missing required key") names the option.
    Json j = two_lights();
    EXPECT_EQ(apply_override(j, "lights[2].type=point"), "lights[2]");
    EXPECT_EQ(j["lights"][2], Json::parse(R"({"type": "point"})"));
    // So is a new member and what it holds; an existing one is not.
    EXPECT_EQ(apply_override(j, "image.width=8"), "image");
    EXPECT_EQ(apply_override(j, "image.height=6"), "image.height");
    EXPECT_EQ(apply_override(j, "lights[0].intensity=0.5"), "lights[0].intensity");
}

TEST(Overrides, ErrorsNameThePathAndTheLength) {
    Json j = two_lights();
    const Json before = j;
    EXPECT_EQ(error_of(j, "lights[3].intensity=1"), "--set lights[3].intensity=1: lights has 2 entries, no index 3 (2 appends)");
    EXPECT_EQ(error_of(j, "lights.9=1"), "--set lights.9=1: lights has 2 entries, no index 9 (2 appends)");
    EXPECT_EQ(error_of(j, "materials[0].diffuse=1"), "--set materials[0].diffuse=1: materials is an object; [0] indexes arrays only");
    EXPECT_EQ(error_of(j, "lights[x]=1"), "--set lights[x]=1: [x] is not an array index");
    EXPECT_EQ(error_of(j, "lights[1=1"), "--set lights[1=1: unclosed [ in the key");
    EXPECT_EQ(error_of(j, "lights..x=1"), "--set lights..x=1: empty component in the key");
    EXPECT_EQ(error_of(j, "lights[1]x=1"), "--set lights[1]x=1: expected . or [ after lights[1]");
    EXPECT_EQ(error_of(j, "lights.one=1"), "--set lights.one=1: lights is an array; \"one\" is not an index");
    EXPECT_EQ(error_of(j, "lights[0].type.x=1"), "--set lights[0].type.x=1: lights[0].type is a string, it has no member \"x\"");
    EXPECT_EQ(j, before);
}

// An error below a path that an option set names the option; a path that
// only shares a prefix of characters (lights[10] and lights[1]) does not.
TEST(Overrides, OriginsHoldTheirPathAndWhatIsBelowIt) {
    const std::string file = "scene.json";
    const Json v = 200;
    auto message = [&](const std::string& path) {
        try {
            Field{v, path, file}.fail("bad");
        } catch (const FieldError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    EXPECT_EQ(message("lights[1].cutoff"), "scene.json: lights[1].cutoff: bad");
    {
        const ValueOrigins scope({{"lights[1]", "--set lights[1]={...}"}, {"lights[1].cutoff", "--set lights.1.cutoff=200"},
                                  {"image", "--set image={}"}});
        EXPECT_EQ(message("lights[1].cutoff"), "--set lights.1.cutoff=200 on scene.json: lights[1].cutoff: bad");
        EXPECT_EQ(message("lights[1].position[0]"), "--set lights[1]={...} on scene.json: lights[1].position[0]: bad");
        EXPECT_EQ(message("lights[1]"), "--set lights[1]={...} on scene.json: lights[1]: bad");
        EXPECT_EQ(message("lights[10].cutoff"), "scene.json: lights[10].cutoff: bad");
        EXPECT_EQ(message("imagery"), "scene.json: imagery: bad");
        EXPECT_EQ(message("lights"), "scene.json: lights: bad");
    }
    EXPECT_EQ(message("lights[1].cutoff"), "scene.json: lights[1].cutoff: bad");  // the scope ended
}

// An error that two values share (eye and target) names every option that
// set one of them, each once, and only those.
TEST(Overrides, ASharedErrorNamesTheOptionsOfEachValue) {
    const std::string file = "scene.json";
    const Json camera = Json::parse(R"({"eye": [0, 1, 0], "target": [0, 1, 0], "fovy": 40})");
    auto message = [&](auto&& fail) {
        try {
            fail();
        } catch (const FieldError& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    auto on_camera = [&] {
        Object o(Field{camera, "camera", file});
        o.fail_on({"eye", "target"}, "eye and target must differ");
    };
    auto on_far = [&] { Field{camera, "camera.far", file}.fail_with({"camera.near"}, "must exceed near"); };
    EXPECT_EQ(message(on_camera), "scene.json: camera: eye and target must differ");
    {
        const ValueOrigins scope({{"camera.fovy", "--set camera.fovy=30"}, {"camera.target", "--set camera.target=[0,1,0]"}});
        EXPECT_EQ(message(on_camera), "--set camera.target=[0,1,0] on scene.json: camera: eye and target must differ");
        EXPECT_EQ(message(on_far), "scene.json: camera.far: must exceed near");
    }
    {
        const ValueOrigins scope({{"camera", "--set camera={...}"}, {"camera.near", "--set camera.near=5"},
                                  {"camera.eye", "--set camera.eye=[0,1,0]"}});
        // The object's own option first, then the members' in the order asked.
        EXPECT_EQ(message(on_camera),
                  "--set camera={...}, --set camera.eye=[0,1,0] on scene.json: camera: eye and target must differ");
        EXPECT_EQ(message(on_far), "--set camera={...}, --set camera.near=5 on scene.json: camera.far: must exceed near");
    }
    // After loading, from the origins a Scene keeps.
    const std::vector<ValueOrigin> kept = {{"image.target_error", "--target-error 0.01"}, {"shading", "--shading flat"}};
    EXPECT_EQ(value_place(kept, file, "image.target_error", {"shading", "color"}),
              "--target-error 0.01, --shading flat on scene.json: image.target_error");
    EXPECT_EQ(value_place(kept, file, "output.aovs", {"color"}), "scene.json: output.aovs");
}

// Only the Python module can pass a NUL byte: the message shows it as \0
// rather than ending there.
TEST(Overrides, ANulByteIsRefusedAndShown) {
    Json j = two_lights();
    EXPECT_EQ(error_of(j, std::string("image.width\0x=1", 15)),
              "--set image.width\\0x=1: holds the character U+0000, which no key or value of a scene may contain");
    EXPECT_EQ(error_of(j, std::string("lights.1.type=a\0b", 17)),
              "--set lights.1.type=a\\0b: holds the character U+0000, which no key or value of a scene may contain");
    EXPECT_NE(error_of(j, "lights.1.type=\"a\\u0000b\"").find("a string holds the character U+0000"), std::string::npos);
    EXPECT_EQ(j, two_lights());
}
