// meshwave for Python: reading and writing animations, encoding, decoding
// (one shot and streaming), metrics. The GIL is released while the codec runs;
// errors come back as meshwave.Error and its subclasses with the codec's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/frame_source.h"
#include "meshwave/io.h"
#include "meshwave/metrics.h"

namespace py = pybind11;
using namespace meshwave;

namespace {

// Python exception classes, created in PYBIND11_MODULE.
PyObject* g_error = nullptr;
PyObject* g_bad_input = nullptr;
PyObject* g_needs_more_data = nullptr;
PyObject* g_limit = nullptr;

[[noreturn]] void Throw(const Status& s) {
  PyObject* type = g_error;
  if (s.message().find("needs more data") != std::string::npos) type = g_needs_more_data;
  else if (s.code() == StatusCode::kLimitExceeded) type = g_limit;
  else if (s.code() == StatusCode::kInvalidArgument) type = PyExc_ValueError;
  else if (s.code() != StatusCode::kCancelled) type = g_bad_input;
  PyErr_SetString(type, s.ToString().c_str());
  throw py::error_already_set();
}

template <typename T>
T Unwrap(Result<T> r) {
  if (!r.ok()) Throw(r.status());
  return std::move(*r);
}

// An animation shared between Python objects; positions are handed out as a
// numpy view that keeps the owner alive.
struct PyAnimation {
  std::shared_ptr<Animation> a = std::make_shared<Animation>();
};

py::array_t<float> PositionsView(py::object self) {
  PyAnimation& p = self.cast<PyAnimation&>();
  const Animation& a = *p.a;
  const py::ssize_t f = py::ssize_t(a.frame_count()), v = py::ssize_t(a.vertex_count);
  return py::array_t<float>({f, v, py::ssize_t(3)}, {v * 12, py::ssize_t(12), py::ssize_t(4)}, p.a->positions.data(), self);
}

py::array_t<int32_t> TrianglesArray(const std::vector<Triangle>& tris) {
  py::array_t<int32_t> out({py::ssize_t(tris.size()), py::ssize_t(3)});
  auto m = out.mutable_unchecked<2>();
  for (size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) m(py::ssize_t(t), k) = int32_t(tris[t][size_t(k)]);
  return out;
}

std::vector<Triangle> TrianglesFrom(py::handle obj, uint32_t vertex_count) {
  auto arr = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(obj);
  if (!arr || arr.ndim() != 2 || arr.shape(1) != 3) throw py::value_error("triangles must be an array of shape (T, 3)");
  std::vector<Triangle> tris(size_t(arr.shape(0)));
  auto r = arr.unchecked<2>();
  for (py::ssize_t t = 0; t < arr.shape(0); ++t)
    for (int k = 0; k < 3; ++k) {
      const int64_t x = r(t, k);
      if (x < 0 || x >= int64_t(vertex_count))
        throw py::value_error("triangle " + std::to_string(t) + ": vertex index " + std::to_string(x) + " out of range (" +
                              std::to_string(vertex_count) + " vertices)");
      tris[size_t(t)][size_t(k)] = uint32_t(x);
    }
  return tris;
}

PyAnimation MakeAnimation(py::handle positions, py::handle triangles, double fps) {
  auto arr = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(positions);
  if (!arr || arr.ndim() != 3 || arr.shape(2) != 3)
    throw py::value_error("positions must be an array of shape (frames, vertices, 3)");
  if (!(fps > 0)) throw py::value_error("fps must be positive");
  PyAnimation p;
  Animation& a = *p.a;
  a.vertex_count = uint32_t(arr.shape(1));
  a.positions.assign(arr.data(), arr.data() + arr.size());
  a.triangles = TrianglesFrom(triangles, a.vertex_count);
  a.frame_rate = fps;
  a.frame_rate_known = true;
  return p;
}

DecodeLimits LimitsFrom(const py::object& limits) {
  DecodeLimits l;
  if (limits.is_none()) return l;
  for (auto item : limits.cast<py::dict>()) {
    const std::string k = item.first.cast<std::string>();
    const uint64_t v = item.second.cast<uint64_t>();
    if (k == "max_vertices") l.max_vertices = v;
    else if (k == "max_frames") l.max_frames = v;
    else if (k == "max_memory_bytes") l.max_memory_bytes = v;
    else throw py::type_error("limits: unknown key '" + k + "' (max_vertices, max_frames, max_memory_bytes)");
  }
  return l;
}

EncodeMode ModeFrom(const std::string& mode, bool* automatic) {
  *automatic = mode == "auto";
  if (mode == "i") return EncodeMode::kTemporal;
  if (mode == "ii") return EncodeMode::kRemeshedTemporal;
  if (mode == "iii" || mode == "auto") return EncodeMode::kSpatioTemporal;
  if (mode == "iv") return EncodeMode::kVertexHierarchy;
  throw py::value_error("mode must be 'i', 'ii', 'iii', 'iv' or 'auto', not '" + mode + "'");
}

py::dict ReportDict(const EncodeReport& r) {
  static const char* const kModeNames[] = {"?", "i", "ii", "iii", "iv"};
  py::dict d;
  d["mode_used"] = kModeNames[r.mode >= 1 && r.mode <= 4 ? r.mode : 0];
  if (r.kg_percent >= 0) d["kg_percent"] = r.kg_percent;
  d["bytes"] = r.bytes;
  d["bpvf"] = r.bpvf;
  d["seconds"] = r.seconds;
  d["seconds_remesh"] = r.seconds_remesh;
  d["seconds_transform_coding"] = r.seconds_transform_coding;
  d["seconds_allocation"] = r.seconds_allocation;
  d["frames"] = r.frames;
  d["input_vertices"] = r.input_vertices;
  d["base_vertices"] = r.base_vertices;
  d["period"] = r.period;
  d["semiregular_vertices"] = r.semiregular_vertices;
  d["bytes_header"] = r.bytes_header;
  d["bytes_base"] = r.bytes_base;
  d["bytes_original_connectivity"] = r.bytes_original;
  d["bytes_attributes"] = r.bytes_attributes;
  d["bytes_texture"] = r.bytes_texture;
  d["bytes_gops"] = r.bytes_gops;
  d["estimated_coding_rms_percent_diag"] = r.estimated_coding_rms;
  if (r.measured_rms >= 0) d["measured_rms_percent_diag"] = r.measured_rms;
  d["peak_memory_bytes"] = r.peak_memory_bytes;
  d["gops_in_flight"] = r.gops_in_flight;
  d["gops_coded_twice"] = r.gops_coded_twice;
  d["gops_spilled"] = r.gops_spilled;
  py::list warnings;
  for (const std::string& w : r.warnings) warnings.append(w);
  d["warnings"] = warnings;
  return d;
}

// A setting's integer, in range, or a ValueError that names it.
template <typename T>
T SettingInt(const std::string& k, py::handle v) {
  // Python's and numpy's integers (operator.index), not floats or bools.
  PyObject* index = py::isinstance<py::bool_>(v) ? nullptr : PyNumber_Index(v.ptr());
  if (!index) {
    PyErr_Clear();
    throw py::type_error("encode: " + k + " must be an integer, not " + std::string(py::str(py::type::of(v).attr("__name__"))));
  }
  const py::int_ as_int = py::reinterpret_steal<py::int_>(index);
  const long long x = PyLong_AsLongLong(as_int.ptr());
  if (x == -1 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::value_error("encode: " + k + " is out of range");
  }
  if (x < static_cast<long long>(std::numeric_limits<T>::min()) ||
      (x > 0 && static_cast<unsigned long long>(x) > static_cast<unsigned long long>(std::numeric_limits<T>::max())))
    throw py::value_error("encode: " + k + " = " + std::to_string(x) + " is out of range");
  return static_cast<T>(x);
}

void ApplySetting(EncoderSettings* s, const std::string& k, py::handle v) {
  if (k == "gop") s->gop = SettingInt<uint32_t>(k, v);
  else if (k == "threads") s->threads = SettingInt<int>(k, v);
  else if (k == "precision") s->precision_bits = SettingInt<uint32_t>(k, v);
  else if (k == "levels") s->remesh.levels = SettingInt<uint32_t>(k, v);
  else if (k == "temporal_levels") s->temporal_levels = SettingInt<uint32_t>(k, v);
  else if (k == "vertex_base") s->vertex_base_vertices = SettingInt<uint32_t>(k, v);
  else if (k == "vertex_blocks") s->vertex_level_blocks = SettingInt<uint32_t>(k, v);
  else if (k == "original_connectivity") s->original_connectivity = v.cast<bool>();
  else if (k == "max_memory") s->max_memory = SettingInt<uint64_t>(k, v);
  else if (k == "auto_remesh") s->auto_remeshed_mode = v.cast<bool>();
  else if (k == "attribute_bits") s->attribute_bits = SettingInt<uint32_t>(k, v);
  else if (k == "texture") s->texture = v.cast<bool>();
  else if (k == "attributes") s->attributes = v.cast<bool>();
  else if (k == "keep_triangle_order") s->keep_triangle_order = v.cast<bool>();
  else if (k == "period") s->period = SettingInt<int>(k, v);
  else throw py::type_error("encode: unknown setting '" + k +
                            "' (gop, threads, precision, levels, temporal_levels, vertex_base, vertex_blocks, "
                            "original_connectivity, max_memory, auto_remesh, attribute_bits, texture, attributes, keep_triangle_order, "
                            "period)");
}

// Animation::polygon_corners as uint32 (faces,), None when every face is a triangle.
py::object FacesArray(const std::vector<uint32_t>& corners) {
  if (corners.empty()) return py::none();
  py::array_t<uint32_t> counts(py::ssize_t(corners.size()));
  std::copy(corners.begin(), corners.end(), counts.mutable_data());
  return counts;
}

py::bytes Encode(py::object animation_or_positions, py::object triangles, py::object rate, py::object quality,
                 py::object max_error, const std::string& mode, py::object report, py::object size, py::kwargs settings) {
  PyAnimation owned;
  const Animation* a = nullptr;
  if (py::isinstance<PyAnimation>(animation_or_positions)) {
    if (!triangles.is_none()) throw py::value_error("encode: give triangles only with a positions array");
    a = animation_or_positions.cast<PyAnimation&>().a.get();
  } else {
    if (triangles.is_none()) throw py::value_error("encode: a positions array needs triangles");
    owned = MakeAnimation(animation_or_positions, triangles, 30.0);
    a = owned.a.get();
  }
  EncoderSettings s;
  bool automatic = false;
  s.mode = ModeFrom(mode, &automatic);
  s.auto_mode = automatic;
  if (!rate.is_none()) s.rate_bpvf = rate.cast<double>();
  if (!quality.is_none()) s.quality = quality.cast<double>();
  if (!max_error.is_none()) s.max_error = max_error.cast<double>();
  if (!size.is_none()) {  // bytes: the rate that gives them (bpvf counts every byte of the stream)
    if (!rate.is_none() || !quality.is_none() || !max_error.is_none())
      throw py::value_error("encode: give one of size, rate, quality and max_error");
    const double bytes = size.cast<double>(), vertex_frames = double(a->vertex_count) * double(a->frame_count());
    if (!(bytes > 0) || !(vertex_frames > 0)) throw py::value_error("encode: size must be above 0 bytes, for a nonempty animation");
    s.rate_bpvf = bytes * 8.0 / vertex_frames;
  }
  for (auto item : settings) ApplySetting(&s, item.first.cast<std::string>(), item.second);
  EncodeReport rep;
  Result<std::vector<uint8_t>> bytes = Status(StatusCode::kCancelled, "not run");
  {
    py::gil_scoped_release release;
    bytes = Encoder(s).Encode(*a, &rep);
  }
  if (!bytes.ok()) Throw(bytes.status());
  if (!report.is_none()) report.cast<py::dict>().attr("update")(ReportDict(rep));
  return py::bytes(reinterpret_cast<const char*>(bytes->data()), bytes->size());
}

DecodeOptions DecodeOptionsFrom(bool original_connectivity, int lod, py::object frames, uint32_t temporal_level,
                                uint64_t max_bytes, py::object limits, int threads) {
  DecodeOptions o;
  o.original_connectivity = original_connectivity;
  o.lod = lod;
  o.temporal_level = temporal_level;
  o.max_bytes = max_bytes;
  o.limits = LimitsFrom(limits);
  o.threads = threads;
  if (!frames.is_none()) {
    auto range = frames.cast<std::pair<int64_t, int64_t>>();
    if (range.first < 0 || range.second <= range.first) throw py::value_error("frames must be (first, end) with end > first >= 0");
    o.first_frame = uint32_t(range.first);
    o.frame_count = uint32_t(range.second - range.first);
  }
  return o;
}

PyAnimation Decode(py::bytes data, bool original_connectivity, int lod, py::object frames, uint32_t temporal_level,
                   uint64_t max_bytes, py::object limits, int threads) {
  const DecodeOptions o = DecodeOptionsFrom(original_connectivity, lod, frames, temporal_level, max_bytes, limits, threads);
  const std::string_view bytes = data;  // pybind11 keeps the bytes object alive for the call
  PyAnimation p;
  Result<Animation> a = Status(StatusCode::kCancelled, "not run");
  {
    py::gil_scoped_release release;
    a = Decoder(o).Decode(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  *p.a = Unwrap(std::move(a));
  return p;
}

py::dict Info(py::bytes data) {
  const std::string_view bytes = data;
  DecodeInfo info;  // from the header chunks alone
  Status st;
  {
    py::gil_scoped_release release;
    st = Decoder(DecodeOptions()).Inspect(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), &info);
  }
  if (!st.ok()) Throw(st);
  static const char* const kModeNames[] = {"?", "i", "ii", "iii", "iv"};
  py::dict d;
  d["mode"] = kModeNames[info.mode >= 1 && info.mode <= 4 ? info.mode : 0];
  d["frames"] = info.frames_in_stream;
  d["input_vertices"] = info.input_vertex_count;
  d["base_vertices"] = info.base_vertices;
  d["levels"] = info.levels;
  d["level_vertices"] = info.level_vertices;
  d["has_original_connectivity"] = info.has_original_connectivity;
  d["fps"] = info.frame_rate;
  d["bytes"] = bytes.size();
  return d;
}

// name -> float32 (vertices, components), copies.
py::dict AttributesDict(const Animation& a) {
  py::dict d;
  for (const meshwave::VertexAttribute& at : a.attributes) {
    const size_t n = at.components ? at.values.size() / at.components : 0;
    py::array_t<float> arr({n, size_t(at.components)});
    std::memcpy(arr.mutable_data(), at.values.data(), at.values.size() * sizeof(float));
    d[py::str(at.name)] = arr;
  }
  return d;
}

// The input's parts and their materials as lists of dicts.
py::list PartsList(const Animation& a) {
  py::list out;
  for (const meshwave::InputPart& p : a.parts) {
    py::dict d;
    d["name"] = p.name;
    d["first_vertex"] = p.first_vertex;
    d["vertex_count"] = p.vertex_count;
    d["first_triangle"] = p.first_triangle;
    d["triangle_count"] = p.triangle_count;
    d["material"] = p.material;
    out.append(d);
  }
  return out;
}

py::list MaterialsList(const Animation& a) {
  static const char* const kAlpha[] = {"OPAQUE", "MASK", "BLEND"};
  py::list out;
  for (const meshwave::Material& m : a.materials) {
    py::dict d;
    d["name"] = m.name;
    d["base_color"] = py::make_tuple(m.base_color[0], m.base_color[1], m.base_color[2], m.base_color[3]);
    d["metallic"] = m.metallic;
    d["roughness"] = m.roughness;
    d["emissive"] = py::make_tuple(m.emissive[0], m.emissive[1], m.emissive[2]);
    d["alpha_mode"] = kAlpha[uint8_t(m.alpha_mode) <= 2 ? uint8_t(m.alpha_mode) : 0];
    d["alpha_cutoff"] = m.alpha_cutoff;
    d["double_sided"] = m.double_sided;
    d["base_color_texture"] = m.base_color_texture;
    out.append(d);
  }
  return out;
}

class PyStreamDecoder {
 public:
  PyStreamDecoder(bool original_connectivity, int lod, uint32_t temporal_level, py::object limits, int threads)
      : decoder_(DecodeOptionsFrom(original_connectivity, lod, py::none(), temporal_level, 0, limits, threads)) {}
  // The frames that became decodable, as (index, positions of shape (V, 3)).
  py::list Push(py::bytes data) {
    const std::string_view bytes = data;
    std::vector<std::pair<uint32_t, std::vector<float>>> frames;
    Status st = Status::Ok();
    {
      py::gil_scoped_release release;
      st = decoder_.Push(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), [&](uint32_t f, const float* p) {
        frames.emplace_back(f, std::vector<float>(p, p + size_t(decoder_.vertex_count()) * 3));
        return true;
      });
    }
    if (!st.ok()) Throw(st);
    py::list out;
    for (auto& [f, pos] : frames) {
      py::array_t<float> a({py::ssize_t(pos.size() / 3), py::ssize_t(3)});
      std::memcpy(a.mutable_data(), pos.data(), pos.size() * 4);
      out.append(py::make_tuple(f, a));
    }
    return out;
  }
  void Finish() const {
    Status st = decoder_.Finish();
    if (!st.ok()) Throw(st);
  }
  bool ended() const { return decoder_.ended(); }
  uint32_t frames_delivered() const { return decoder_.frames_delivered(); }
  uint32_t vertex_count() const { return decoder_.vertex_count(); }
  py::object triangles() const {
    const Animation* s = decoder_.shape();
    if (!s) return py::none();
    return TrianglesArray(s->triangles);
  }
  py::object attributes() const {
    const Animation* s = decoder_.shape();
    if (!s) return py::none();
    return AttributesDict(*s);
  }
  py::object faces() const {
    const Animation* s = decoder_.shape();
    return s ? FacesArray(s->polygon_corners) : py::none();
  }

 private:
  StreamDecoder decoder_;
};

}  // namespace

PYBIND11_MODULE(_meshwave, m) {
  m.doc() = "meshwave: compression of mesh animations (native module; use the meshwave package).";
  static py::exception<std::runtime_error> error(m, "Error");
  static py::exception<std::runtime_error> bad_input(m, "BadInputError", error.ptr());
  static py::exception<std::runtime_error> needs_more(m, "NeedsMoreDataError", error.ptr());
  static py::exception<std::runtime_error> limit(m, "LimitError", error.ptr());
  g_error = error.ptr();
  g_bad_input = bad_input.ptr();
  g_needs_more_data = needs_more.ptr();
  g_limit = limit.ptr();

  py::class_<PyAnimation>(m, "Animation",
                          "An animation: frames of float32 positions over one triangle list.\n\n"
                          "Animation(positions, triangles, fps=30.0) copies positions (frames x vertices x 3)\n"
                          "and triangles (T x 3). `positions` is a view into the animation (no copy).")
      .def(py::init(&MakeAnimation), py::arg("positions"), py::arg("triangles"), py::arg("fps") = 30.0)
      .def_property_readonly("positions", &PositionsView, "float32 array (frames, vertices, 3), a view without a copy")
      .def_property_readonly("triangles", [](const PyAnimation& p) { return TrianglesArray(p.a->triangles); },
                             "int32 array (triangles, 3)")
      .def_property_readonly(
          "faces", [](const PyAnimation& p) { return FacesArray(p.a->polygon_corners); },
          "with polygons (an OBJ's, PLY's or OFF's faces of more than 3 corners): each face's corner count, face i "
          "being the next count - 2 rows of `triangles`, the fan of its corners from the first; None when every face "
          "is a triangle")
      .def_property_readonly("fps", [](const PyAnimation& p) { return p.a->frame_rate; }, "frames per second")
      .def_property_readonly("frame_count", [](const PyAnimation& p) { return p.a->frame_count(); })
      .def_property_readonly("vertex_count", [](const PyAnimation& p) { return p.a->vertex_count; })
      .def_property_readonly(
          "attributes", [](const PyAnimation& p) { return AttributesDict(*p.a); },
          "the input's static vertex attributes (glTF TEXCOORD_n, COLOR_0): name -> float32 (vertices, components)")
      .def_property_readonly(
          "texture",
          [](const PyAnimation& p) -> py::object {
            if (p.a->texture.empty()) return py::none();
            return py::make_tuple(p.a->texture.mime_type,
                                  py::bytes(reinterpret_cast<const char*>(p.a->texture.bytes.data()), p.a->texture.bytes.size()));
          },
          "the input's base color texture as (mime_type, bytes), or None")
      .def_property_readonly("parts", [](const PyAnimation& p) { return PartsList(*p.a); },
                             "the input's parts (a glTF input's primitives): dicts of name, first_vertex, vertex_count, "
                             "first_triangle, triangle_count, material (an index into materials, -1: none)")
      .def_property_readonly("materials", [](const PyAnimation& p) { return MaterialsList(*p.a); },
                             "the parts' materials: dicts of name, base_color, metallic, roughness, emissive, alpha_mode, "
                             "alpha_cutoff, double_sided, base_color_texture")
      .def("__repr__", [](const PyAnimation& p) {
        return "<meshwave.Animation " + std::to_string(p.a->frame_count()) + " frames of " + std::to_string(p.a->vertex_count) +
               " vertices, " + std::to_string(p.a->triangles.size()) + " triangles>";
      });

  m.def(
      "read_animation",
      [](const std::string& path, double fps, const std::string& clip, int node, const std::string& mesh) {
        ReadOptions o;
        o.gltf_fps = fps;
        o.gltf_clip = clip;
        o.gltf_node = node;
        o.mesh_path = mesh;
        PyAnimation p;
        Result<Animation> a = Status(StatusCode::kCancelled, "not run");
        {
          py::gil_scoped_release release;
          a = ReadAnimation(path, o);
        }
        *p.a = Unwrap(std::move(a));
        return p;
      },
      py::arg("path"), py::arg("fps") = 0.0, py::arg("clip") = "", py::arg("node") = -1, py::arg("mesh") = "",
      "Reads an animation: a directory or glob of OBJ/PLY/OFF frames, NAME.pc2/.mdd with its mesh beside it\n"
      "(or `mesh`), or glTF (.gltf/.glb) baked at `fps` (0: the rate the clip records, as meshwave's glTF output\n"
      "does, else 30) for `clip` (index, name, 'all', 'none'; default the first).");
  m.def(
      "write_animation",
      [](const std::string& path, const PyAnimation& p) {
        Status st = Status::Ok();
        {
          py::gil_scoped_release release;
          st = WriteAnimation(*p.a, path);
        }
        if (!st.ok()) Throw(st);
      },
      py::arg("path"), py::arg("animation"),
      "Writes NAME.pc2 / NAME.mdd (and NAME.obj beside it) or a directory of OBJ frames.");
  m.def("encode", &Encode, py::arg("animation_or_positions"), py::arg("triangles") = py::none(), py::arg("rate") = py::none(),
        py::arg("quality") = py::none(), py::arg("max_error") = py::none(), py::arg("mode") = "auto",
        py::arg("report") = py::none(), py::arg("size") = py::none(),
        "Encodes an Animation (or a positions array with `triangles`) into .mwv bytes.\n\n"
        "Give at most one of rate (bits per vertex per frame), size (bytes of the stream), quality (0-100)\n"
        "and max_error (RMS surface distance, % of the diagonal). `report`: a dict that receives the encoder's report (the keys of\n"
        "`meshwave encode --json`). Settings: gop, threads, precision, levels, temporal_levels, vertex_base,\n"
        "vertex_blocks, original_connectivity, max_memory, auto_remesh, attribute_bits, texture,\n"
        "attributes (False: no vertex attributes nor texture), keep_triangle_order, period (-1: found by the encoder, the default; 0: none; P: frames repeat every P).");
  m.def("decode", &Decode, py::arg("data"), py::arg("original_connectivity") = false, py::arg("lod") = -1,
        py::arg("frames") = py::none(), py::arg("temporal_level") = 0, py::arg("max_bytes") = 0, py::arg("limits") = py::none(),
        py::arg("threads") = 0,
        "Decodes .mwv bytes into an Animation. frames: (first, end); lod: level of detail (-1 finest);\n"
        "temporal_level k: every 2^k-th frame; max_bytes: decode that prefix only; limits: dict of\n"
        "max_vertices, max_frames, max_memory_bytes.");
  m.def("info", &Info, py::arg("data"), "What a .mwv stream holds: mode, frames, vertices, levels.");
  py::class_<PyStreamDecoder>(m, "StreamDecoder",
                              "Push the bytes of a stream as they arrive; each push returns the frames that became\n"
                              "decodable, as (frame index, float32 array (vertices, 3)).")
      .def(py::init<bool, int, uint32_t, py::object, int>(), py::arg("original_connectivity") = false, py::arg("lod") = -1,
           py::arg("temporal_level") = 0, py::arg("limits") = py::none(), py::arg("threads") = 0)
      .def("push", &PyStreamDecoder::Push, py::arg("data"))
      .def("finish", &PyStreamDecoder::Finish, "Raises NeedsMoreDataError if the stream has not ended.")
      .def_property_readonly("ended", &PyStreamDecoder::ended)
      .def_property_readonly("frames_delivered", &PyStreamDecoder::frames_delivered)
      .def_property_readonly("vertex_count", &PyStreamDecoder::vertex_count)
      .def_property_readonly("triangles", &PyStreamDecoder::triangles, "int32 (T, 3) once the header chunks are in, else None")
      .def_property_readonly("attributes", &PyStreamDecoder::attributes,
                             "the input's static vertex attributes (name -> float32 (V, components)) after the first GOP, else None")
      .def_property_readonly("faces", &PyStreamDecoder::faces,
                             "with polygons, each face's corner count (as Animation.faces) after the first GOP, "
                             "else None");
  m.def(
      "kg",
      [](const PyAnimation& ref, const PyAnimation& test) {
        Result<double> r = Status(StatusCode::kCancelled, "not run");
        {
          py::gil_scoped_release release;
          r = KarniGotsmanError(*ref.a, *test.a);
        }
        return Unwrap(std::move(r));
      },
      py::arg("reference"), py::arg("test"), "Karni-Gotsman error in % (same vertex count).");
  m.def(
      "surface_distance",
      [](const PyAnimation& ref, const PyAnimation& test, size_t frame_step, int threads) {
        AnimationErrorOptions o;
        o.frame_step = std::max<size_t>(frame_step, 1);
        o.threads = threads;
        Result<AnimationError> r = Status(StatusCode::kCancelled, "not run");
        {
          py::gil_scoped_release release;
          r = CompareAnimations(*ref.a, *test.a, o);
        }
        const AnimationError e = Unwrap(std::move(r));
        py::dict d;
        d["frames"] = e.frames;
        d["diagonal"] = e.diagonal;
        if (e.rms_percent_diag) d["rms_percent_diag"] = *e.rms_percent_diag;
        if (e.hausdorff_percent_diag) d["hausdorff_percent_diag"] = *e.hausdorff_percent_diag;
        if (e.kg_percent) d["kg_percent"] = *e.kg_percent;
        if (e.sted) d["sted"] = *e.sted;
        return d;
      },
      py::arg("reference"), py::arg("test"), py::arg("frame_step") = 1, py::arg("threads") = 0,
      "Symmetric surface distance in % of the reference's diagonal (RMS and Hausdorff, on every\n"
      "frame_step-th frame), with KG and STED where the meshes allow.");
}
