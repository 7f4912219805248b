// pcl_gaml._pcl_gaml: the compiled part of the `pcl_gaml` Python package
// (pcl_gaml/python/pcl_gaml/__init__.py re-exports it).
#include <dlfcn.h>

#include <filesystem>
#include <initializer_list>
#include <utility>

#include "bindings.h"
#include "pcl_gaml/error.h"
#include "pcl_gaml/learn/runtime.h"

namespace pcl_gaml::python {

namespace {

// The Python exception types; created once, alive as long as the process.
py::handle error_type, invalid_input_type, io_error_type, format_error_type, not_found_type;

py::handle newException(py::module_& m, const char* name, const char* doc, std::initializer_list<py::handle> bases) {
  py::tuple base_tuple(bases.size());
  size_t i = 0;
  for (py::handle b : bases) base_tuple[i++] = py::reinterpret_borrow<py::object>(b);
  const std::string full = std::string("pcl_gaml.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(full.c_str(), doc, base_tuple.ptr(), nullptr);
  if (type == nullptr) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // takes a reference; the one we keep is leaked on purpose
  return py::handle(type);
}

void raise(py::handle type, const char* message,
           std::initializer_list<std::pair<const char*, std::string>> attributes = {}) {
  py::object exc = py::reinterpret_borrow<py::object>(type)(message);
  for (const auto& [key, value] : attributes) exc.attr(key) = value;
  PyErr_SetObject(type.ptr(), exc.ptr());
}

void registerExceptions(py::module_& m) {
  error_type = newException(m, "Error",
                            "Base of every pcl_gaml error (a RuntimeError). The message is the C++ one: it names\n"
                            "the file and the field, or the argument, that was wrong.",
                            {PyExc_RuntimeError});
  invalid_input_type = newException(
      m, "InvalidInput",
      "An argument is invalid (also a ValueError): an array of the wrong dtype or shape (the message\n"
      "names the argument, what was expected and what was given), an empty mask, a pose that does not\n"
      "fit its view, too few context views, an unknown option value.",
      {error_type, PyExc_ValueError});
  io_error_type = newException(m, "IoError",
                               "A file is missing, unreadable or cannot be written (also an OSError).\n"
                               "Attribute: path (the file).",
                               {error_type, PyExc_OSError});
  format_error_type = newException(m, "FormatError",
                                   "A file exists but its content is wrong: corrupt image or PLY, malformed\n"
                                   "JSON/YAML, a missing key, a model or embedding file of another version\n"
                                   "(also a ValueError). Attributes: path, field.",
                                   {error_type, PyExc_ValueError});
  not_found_type = newException(m, "NotFound",
                                "What was asked for is not there, e.g. an object not annotated in an image\n"
                                "(also a LookupError). An estimate that finds no object is not an error:\n"
                                "its result has found == False and a reason.",
                                {error_type, PyExc_LookupError});
  py::register_local_exception_translator([](std::exception_ptr p) {
    if (!p) return;
    try {
      std::rethrow_exception(p);
    } catch (const FormatError& e) {
      raise(format_error_type, e.what(), {{"path", e.path()}, {"field", e.field()}});
    } catch (const IoError& e) {
      raise(io_error_type, e.what(), {{"path", e.path()}});  // not OSError.filename: it would change str()
    } catch (const InvalidInput& e) {
      raise(invalid_input_type, e.what());
    } catch (const NotFound& e) {
      raise(not_found_type, e.what());
    } catch (const Error& e) {
      raise(error_type, e.what());
    }
  });
}

}  // namespace

std::string defaultModelPath() {
  namespace fs = std::filesystem;
  const fs::path name = "models/gaml_pbr_gnn.model";
  Dl_info info{};
  // This shared object's own file: <build>/pcl_gaml/python/pcl_gaml/ or <prefix>/lib/python3.X/...
  if (dladdr(reinterpret_cast<void*>(&defaultModelPath), &info) != 0 && info.dli_fname != nullptr) {
    std::error_code ec;
    const fs::path self = fs::canonical(info.dli_fname, ec);
    for (fs::path dir = self.parent_path(); !ec && !dir.empty() && dir != dir.root_path(); dir = dir.parent_path()) {
      if (fs::exists(dir / "share" / name)) return (dir / "share" / name).string();
      if (fs::exists(dir / "share/pcl_gaml" / name)) return (dir / "share/pcl_gaml" / name).string();
    }
  }
  for (const char* root : {GAML_INSTALL_DATADIR, GAML_SOURCE_DIR "/share"})
    if (fs::exists(fs::path(root) / name)) return (fs::path(root) / name).string();
  return (fs::path(GAML_INSTALL_DATADIR) / name).string();  // missing: Model.load names it
}

}  // namespace pcl_gaml::python

PYBIND11_MODULE(_pcl_gaml, m) {
  using namespace pcl_gaml::python;
  // Every docstring starts with its Python signature (NumPy shapes and dtypes, not pybind11's
  // "handle"), so pybind11's own is left out.
  py::options options;
  options.disable_function_signatures();
  m.doc() = "The compiled part of pcl_gaml; use `import pcl_gaml`.";
  m.attr("__version__") = GAML_VERSION;
  registerExceptions(m);
  m.def(
      "set_threads", [](int threads) {
        if (threads < 1) throw pcl_gaml::InvalidInput("set_threads: threads must be >= 1, got " + std::to_string(threads));
        pcl_gaml::learn::configureRuntime(threads);
      },
      py::arg("threads"),
      "set_threads(threads: int) -> None\n\n"
      "LibTorch's intra-op threads for the learned stages (the gaml tool's --threads, default 2\n"
      "there; LibTorch's own default here). Also keeps freed tensor memory in the process, which\n"
      "the library's benchmarks found 5x faster on VMs. Call it once, before the first Model.");
  m.def(
      "set_network_math", [](const std::string& name) {
        pcl_gaml::learn::setNetworkMath(pcl_gaml::learn::networkMathFromName(name));
      },
      py::arg("math"),
      "set_network_math(math: str) -> None\n\n"
      "How the networks' products are computed without gradients, process-wide (the gaml tool's\n"
      "--network-math): 'onednn' (the default: float32 through oneDNN), 'float32' (LibTorch's\n"
      "BLAS, every answer before session 29), 'mixed' (the keypoint decoder in bfloat16) or\n"
      "'bfloat16'. Training is always float32. An unknown name raises InvalidInput.");
  m.def(
      "network_math", [] { return std::string(pcl_gaml::learn::networkMathName(pcl_gaml::learn::networkMath())); },
      "network_math() -> str\n\nThe math set_network_math() set ('onednn' by default).");
  m.def("default_model_path", &defaultModelPath,
        "default_model_path() -> str\n\n"
        "The shipped model share/models/gaml_pbr_gnn.model: beside the build tree this module was\n"
        "built in, or under the install prefix's share/pcl_gaml/.");
  m.def(
      "_init_numpy", [] { return py::dtype::of<float>(); },
      "_init_numpy() -> numpy.dtype\n\nLoads NumPy's C API (pcl_gaml/__init__.py calls it once, with NumPy 2's deprecation of\n"
      "numpy.core silenced: pybind11 2.10 looks the API up there).");
  bindData(m);
  bindPipeline(m);
}
