// The Python module `glanz`: the scene, --set, the render and its writers of
// the command line (render/run.h), on scenes held in memory.
#include "core/error.h"
#include "render/error.h"
#include "render/image_output.h"
#include "render/progress.h"
#include "render/plan_info.h"
#include "render/run.h"
#include "scene/json_text.h"
#include "scene/overrides.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace py = pybind11;
using namespace py::literals;

namespace {

using Clock = std::chrono::steady_clock;

py::object json_module() { return py::module_::import("json"); }

py::object to_python(const nlohmann::ordered_json& j) { return json_module().attr("loads")(j.dump()); }

// A Python value as JSON text (NumPy scalars and arrays too), or a str as
// its UTF-8; an InputError "WHAT is not JSON (why)" where it is neither (NaN, a set, a
// lone surrogate).
std::string json_text(const py::handle& value, const std::string& what, const std::string& path = "") {
    const py::cpp_function plain([](py::object o) -> py::object {
        if (py::hasattr(o, "tolist")) return o.attr("tolist")();
        throw py::type_error("a " + std::string(py::str(o.get_type().attr("__name__"))) + " has no JSON form");
    });
    try {
        if (py::isinstance<py::str>(value)) {
            const py::bytes utf8 = value.attr("encode")("utf-8");
            return std::string(utf8);
        }
        return json_module().attr("dumps")(value, "allow_nan"_a = false, "default"_a = plain).cast<std::string>();
    } catch (py::error_already_set& e) {
        if (!e.matches(PyExc_TypeError) && !e.matches(PyExc_ValueError)) throw;  // UnicodeError is a ValueError
        throw glanz::InputError(what + " is not JSON (" + std::string(py::str(e.value())) + ")", "", path);
    }
}

// A Python value as --set's VALUE: a str is that text (JSON, or else a
// plain string); anything else becomes JSON.
std::string value_text(const std::string& key, const py::handle& value) {
    return json_text(value, "--set " + key + ": the value", key);
}

// An InputError raised while `label`'s scene is read, loaded or set names
// it as its file, where the error has none of its own.
template <class F>
auto naming(const std::string& label, F&& f) {
    try {
        return f();
    } catch (glanz::InputError& e) {
        if (e.file.empty()) e.file = label;
        throw;
    }
}

struct PyScene {
    glanz::Json json;
    std::string label;           // the file as given, or <dict> / <string>
    std::filesystem::path base;  // mesh and data paths are relative to it
    std::shared_ptr<const glanz::Scene> scene;
    std::shared_ptr<const glanz::Plan> plan;
    double load_seconds = 0;

    // pybind11 before 3.0 lets Scene.__new__(Scene) make a wrapper whose
    // value was never constructed, and hands that storage to the first
    // method called on it (pybind11 issue 6153): a crash. Storage from here
    // holds an empty PyScene, which render and info refuse (made()); the
    // constructors build over it, as an empty PyScene owns no memory.
    static void* operator new(std::size_t size) {
        void* p = ::operator new(size);
        return ::new (p) PyScene();
    }
    static void operator delete(void* p) { ::operator delete(p); }
    const PyScene& made() const {
        if (!scene) throw py::type_error("glanz.Scene: this one was made by Scene.__new__ without __init__: it holds no scene");
        return *this;
    }

    // Loads `json` as the CLI loads its file after the overrides.
    void load() {
        const auto t0 = Clock::now();
        naming(label, [&] {
            auto s = std::make_shared<const glanz::Scene>(glanz::load_scene_json(json, label, base));
            auto p = std::make_shared<const glanz::Plan>(glanz::make_plan(*s));
            // What a render would refuse of the scene, as `glanz info` does.
            if (glanz::renders_batches(*p)) glanz::check_error_supported(*s, *p);
            plan = std::move(p);
            scene = std::move(s);
        });
        load_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    }

    static PyScene from_file(const std::filesystem::path& file) {
        PyScene s{naming(file.string(), [&] { return glanz::read_scene_file(file); }), file.string(),
                  std::filesystem::absolute(file).parent_path(), {}, {}, 0};
        s.load();
        return s;
    }

    static PyScene from_python(const py::object& src, std::optional<std::filesystem::path> base) {
        const bool text = py::isinstance<py::str>(src);
        if (!text && !py::isinstance<py::dict>(src)) throw py::type_error("Scene: expected a dict or a JSON string");
        if (base && base->empty()) throw py::value_error("Scene: base is empty; give a folder, or leave it out for the current one");
        const std::string label = text ? "<string>" : "<dict>";
        PyScene scene{naming(label, [&] { return glanz::parse_json_text(json_text(src, label), label); }), label,
                      std::filesystem::absolute(base.value_or(std::filesystem::current_path())), {}, {}, 0};
        scene.load();
        return scene;
    }

    // --set KEY=VALUE, checked by loading the changed scene; on an error the
    // scene stays as it was.
    void set(const std::string& key, const py::handle& value) {
        PyScene changed = *this;
        naming(label, [&] {
            if (key.find('=') != std::string::npos) throw glanz::InputError("--set " + key + ": a key has no '='", "", key);
            glanz::apply_override(changed.json, key + "=" + value_text(key, value));
        });
        changed.load();
        *this = std::move(changed);
    }
};

struct PyResult {
    std::shared_ptr<const glanz::Film> film;
    std::shared_ptr<const glanz::Scene> scene;
    py::dict stats;

    // A layer of the film as a read-only array over its own memory, which
    // the array keeps alive.
    template <class T, class A>
    py::array layer(const std::vector<T, A>& v, int channels) const {
        static_assert(sizeof(T) == std::size_t(1 + (sizeof(T) > 4) * 2) * sizeof(float));
        const auto h = py::ssize_t(film->height), w = py::ssize_t(film->width);
        auto* owner = new std::shared_ptr<const glanz::Film>(film);
        py::capsule keep(owner, [](void* p) { delete static_cast<std::shared_ptr<const glanz::Film>*>(p); });
        const auto* data = reinterpret_cast<const float*>(v.data());
        const py::ssize_t px = sizeof(T);
        py::array a = channels == 1 ? py::array(py::dtype::of<float>(), {h, w}, {w * px, px}, data, keep)
                                    : py::array(py::dtype::of<float>(), {h, w, py::ssize_t(channels)},
                                                {w * px, px, py::ssize_t(sizeof(float))}, data, keep);
        py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
        return a;
    }

    py::array image() const {
        static_assert(sizeof(glanz::Color) == 3 * sizeof(float));
        return layer(film->color, 3);
    }

    py::dict aovs() const {
        static_assert(sizeof(glanz::vec3) == 3 * sizeof(float));
        py::dict d;
        glanz::for_each_layer(*film, [&](const std::string& aov, const std::string&, auto channels, const auto& l) {
            if (!aov.empty() && !l.empty()) d[py::str(aov)] = layer(l, int(channels.size()));
        });
        return d;
    }

    void save(const std::filesystem::path& path) const {
        glanz::check_output(path, scene->output);
        glanz::check_written_files(*scene, path);
        py::gil_scoped_release release;
        glanz::write_rendered(*film, *scene, path);
    }
};

// The Python error indicator, taken while the GIL is held and raised again
// once the render has stopped.
struct PendingError {
    PyObject *type = nullptr, *value = nullptr, *trace = nullptr;
    explicit operator bool() const { return type != nullptr; }
    void take() { PyErr_Fetch(&type, &value, &trace); }
    [[noreturn]] void raise() {
        PyErr_Restore(type, value, trace);
        throw py::error_already_set();
    }
};

PyResult render(const PyScene& source, std::optional<int> spp, int threads, std::optional<std::uint64_t> seed,
                const py::object& progress, std::optional<double> target_error) {
    if (threads < 0 || threads > 4096) throw py::value_error("render: threads must be in [0, 4096]");
    // The render's own scene and plan: the GIL is released while it runs,
    // and another thread, or the progress callable, may set `source`.
    std::shared_ptr<const glanz::Scene> held = source.made().scene;
    std::shared_ptr<const glanz::Plan> plan = source.plan;
    double load_seconds = source.load_seconds;
    if (spp || seed || target_error) {
        PyScene changed = source;
        if (spp) changed.set("image.spp", py::int_(*spp));
        if (seed) changed.set("image.seed", py::int_(*seed));
        if (target_error) changed.set("image.target_error", py::float_(*target_error));
        held = changed.scene;
        plan = changed.plan;
        load_seconds = changed.load_seconds;
    }
    const bool bar_on = py::isinstance<py::bool_>(progress) && progress.cast<bool>();
    const bool call = !progress.is_none() && !py::isinstance<py::bool_>(progress);
    if (call && !PyCallable_Check(progress.ptr())) throw py::type_error("render: progress must be a bool or a callable");
    const glanz::Scene& scene = *held;
    // Progress as tiles of one image: a share f of the whole render (of every
    // round, with a target error) is f · total tiles, never going backwards;
    // the tests check that the last count is the total.
    constexpr int side = glanz::tile_size;
    const int total = ((scene.image.width + side - 1) / side) * ((scene.image.height + side - 1) / side);

    std::atomic<bool> cancel{false};
    std::atomic<int> tiles_done{0};
    glanz::ProgressBar bar(bar_on);
    glanz::RenderOptions ro;
    // What an 8-bit save shows, from each sample, as the CLI's 8-bit outputs.
    ro.display = glanz::RenderOptions::Display{scene.output.tonemap, glanz::exposure_scale(scene.output)};
    ro.cancel = &cancel;
    ro.progress = [&](double f) {
        const int d = int(std::lround(std::clamp(f, 0.0, 1.0) * total));
        for (int seen = tiles_done.load(); d > seen && !tiles_done.compare_exchange_weak(seen, d);) {
        }
        bar.update(f);
    };

    std::optional<glanz::Rendered> out;
    std::exception_ptr failure;
    PendingError pending;
    std::mutex m;
    std::condition_variable cv;
    bool finished = false;
    {
        py::gil_scoped_release release;
        // The render runs on a worker; this thread waits, and every few
        // milliseconds takes the GIL to run Python's signal handlers
        // (Ctrl-C) and the progress callable.
        std::thread worker([&] {
            try {
                out.emplace(glanz::render_loaded(scene, *plan, threads, ro));
            } catch (...) {
                failure = std::current_exception();
            }
            std::lock_guard lock(m);
            finished = true;
            cv.notify_one();
        });
        int reported = 0;
        for (bool last = false; !last;) {
            {
                std::unique_lock lock(m);
                last = cv.wait_for(lock, std::chrono::milliseconds(5), [&] { return finished; });
            }
            if (pending) continue;
            py::gil_scoped_acquire gil;
            if (PyErr_CheckSignals() != 0) {
                pending.take();
            } else if (call && tiles_done.load() != reported) {
                reported = tiles_done.load();
                try {
                    progress(reported, total);
                } catch (py::error_already_set& e) {
                    e.restore();
                    pending.take();
                }
            }
            if (pending) cancel = true;
        }
        worker.join();
    }
    bar.finish();
    if (pending) pending.raise();
    if (failure) std::rethrow_exception(failure);

    glanz::Timings t = out->time;
    t.load = load_seconds;
    t.total = t.load + t.bvh + t.render;
    PyResult r;
    r.stats = to_python(glanz::stats_json(t, out->stats, scene, out->threads, out->error ? &*out->error : nullptr));
    r.film = std::make_shared<const glanz::Film>(std::move(out->film));
    r.scene = held;
    return r;
}

}  // namespace

PYBIND11_MODULE(glanz, m) {
    m.doc() = "glanz, a renderer for local illumination (see docs/python.md)";

    // InputError: bad input, with the file and the JSON path beside the CLI's message.
    py::dict attrs;
    attrs["file"] = py::none();
    attrs["path"] = py::none();
    attrs["__doc__"] = "Bad input (scene, value, path, file): .file and .path (the JSON path) say where.";
    static py::handle input_error = PyErr_NewException("glanz.InputError", PyExc_ValueError, attrs.ptr());
    m.add_object("InputError", input_error);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const py::error_already_set&) {
            throw;
        } catch (const py::builtin_exception&) {
            throw;
        } catch (const glanz::InputError& e) {
            py::object err = py::reinterpret_borrow<py::object>(input_error)(e.what());
            if (!e.file.empty()) err.attr("file") = e.file;
            if (!e.path.empty()) err.attr("path") = e.path;
            PyErr_SetObject(input_error.ptr(), err.ptr());
        } catch (const std::exception& e) {
            // Anything else is an internal failure, as the CLI's exit status 1.
            PyErr_SetString(PyExc_RuntimeError, e.what());
        }
    });

    py::class_<PyScene>(m, "Scene", "A scene: loaded, checked and prepared as `glanz render` loads it.")
        .def(py::init(&PyScene::from_python), "scene"_a, py::kw_only(), "base"_a = py::none(),
             "A scene from a dict or a JSON string; relative paths in it resolve against `base` (default: the "
             "current directory).")
        .def_static("load", &PyScene::from_file, "file"_a, "A scene file; its paths resolve against its folder.")
        .def("set", &PyScene::set, "path"_a, "value"_a,
             "--set PATH=VALUE: a str is parsed as --set's VALUE (JSON, else a plain string), other values are "
             "JSON. Raises InputError and leaves the scene as it was when the result does not load.")
        .def("copy", [](const PyScene& s) { return s; })
        .def_property_readonly("json", [](const PyScene& s) { return json_module().attr("loads")(s.json.dump()); },
                               "The scene's JSON after every set, as Python values (a copy).")
        .def_property_readonly("file", [](const PyScene& s) { return s.label; })
        .def("__repr__", [](const PyScene& s) { return "<glanz.Scene " + s.label + ">"; });

    py::class_<PyResult>(m, "Result", "A rendered film.")
        .def_property_readonly("image", &PyResult::image,
                               "float32 (H, W, 3), linear, before tone mapping; read-only, over the film's memory")
        .def_property_readonly("aovs", &PyResult::aovs, "The AOV layers the scene asks for, by their EXR layer names")
        .def_readonly("stats", &PyResult::stats, "What --stats writes (time.write is 0: nothing was written)")
        .def("save", &PyResult::save, "path"_a, "Writes the image as `glanz render -o` does (EXR, PNG, JPEG, TIFF)");

    m.def("render", &render, "scene"_a, py::kw_only(), "spp"_a = py::none(), "threads"_a = 0, "seed"_a = py::none(),
          "progress"_a = false, "target_error"_a = py::none(),
          "Renders `scene` (spp, seed and target_error, when given, set image.spp, image.seed and "
          "image.target_error for this render; threads 0: all "
          "cores). The GIL is released while it runs; Ctrl-C stops it within a tile and raises KeyboardInterrupt. "
          "progress: True for the CLI's bar on stderr, or a callable (done, total) in tiles, called from this thread.");
    m.def("info", [](const PyScene& s) { return to_python(glanz::info_json(*s.made().scene, *s.plan)); }, "scene"_a,
          "The plan that `glanz info` prints, as a dict.");
}
