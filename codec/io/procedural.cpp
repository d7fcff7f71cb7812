#include "meshwave/procedural.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace meshwave {
namespace {
constexpr double kPi = 3.14159265358979323846;

void RepeatFrame0(Animation* a, uint32_t frames) {
  const size_t n = size_t(a->vertex_count) * 3;
  a->positions.resize(n * frames);
  for (uint32_t f = 1; f < frames; ++f) std::copy(a->positions.begin(), a->positions.begin() + long(n), a->positions.begin() + long(n * f));
}
}  // namespace

Animation MakeTexturedTorus(uint32_t major, uint32_t minor, uint32_t frames) {
  const Animation welded = MakeWavingTorus(major, minor, frames);
  Animation a = EmptyLike(welded);
  const uint32_t cols = minor + 1;
  a.vertex_count = (major + 1) * cols;
  for (uint32_t i = 0; i < major; ++i)
    for (uint32_t j = 0; j < minor; ++j) {
      const uint32_t v00 = i * cols + j, v10 = (i + 1) * cols + j, v11 = (i + 1) * cols + j + 1, v01 = i * cols + j + 1;
      a.triangles.push_back({v00, v10, v11});
      a.triangles.push_back({v00, v11, v01});
    }
  a.positions.resize(size_t(frames) * a.vertex_count * 3);
  for (uint32_t f = 0; f < frames; ++f)
    for (uint32_t i = 0; i <= major; ++i)
      for (uint32_t j = 0; j <= minor; ++j)
        std::copy_n(welded.vertex(f, (i % major) * minor + j % minor), 3, a.frame(f) + 3 * size_t(i * cols + j));
  VertexAttribute uv{"TEXCOORD_0", 2, {}}, color{"COLOR_0", 3, {}};
  for (uint32_t i = 0; i <= major; ++i)
    for (uint32_t j = 0; j <= minor; ++j) {
      uv.values.push_back(float(i) / float(major));
      uv.values.push_back(float(j) / float(minor));
      const double u = 2 * kPi * i / major;
      color.values.push_back(float(0.5 + 0.5 * std::cos(u)));
      color.values.push_back(float(0.5 + 0.5 * std::sin(u)));
      color.values.push_back(float(j) / float(minor));
    }
  a.attributes = {std::move(uv), std::move(color)};
  return a;
}

Animation MakeTorusParts(uint32_t parts, uint32_t major, uint32_t minor, uint32_t frames) {
  const Animation one = MakeWavingTorus(major, minor, frames);
  Animation a = EmptyLike(one);
  a.vertex_count = one.vertex_count * parts;
  a.positions.resize(size_t(frames) * a.vertex_count * 3);
  Material red, blue;
  red.name = "red", red.base_color = {0.8f, 0.1f, 0.1f, 1.f}, red.metallic = 0, red.roughness = 0.5f;
  blue.name = "blue", blue.base_color = {0.1f, 0.2f, 0.9f, 0.5f}, blue.metallic = 0.25f, blue.roughness = 0.75f;
  blue.alpha_mode = Material::Alpha::kBlend, blue.double_sided = true, blue.emissive = {0.f, 0.f, 0.5f};
  a.materials = {red, blue};
  for (uint32_t k = 0; k < parts; ++k) {
    InputPart p;
    p.name = "torus " + std::to_string(k);
    p.first_vertex = k * one.vertex_count, p.vertex_count = one.vertex_count;
    p.first_triangle = uint32_t(a.triangles.size()), p.triangle_count = uint32_t(one.triangles.size());
    p.material = k >= 2 && k % 3 == 2 ? -1 : int(k % 2);
    a.parts.push_back(p);
    for (const Triangle& t : one.triangles) a.triangles.push_back({t[0] + p.first_vertex, t[1] + p.first_vertex, t[2] + p.first_vertex});
    for (uint32_t f = 0; f < frames; ++f)
      for (uint32_t v = 0; v < one.vertex_count; ++v) {
        const float* q = one.vertex(f, v);
        float* o = a.frame(f) + 3 * size_t(p.first_vertex + v);
        o[0] = q[0] + 3.f * float(k), o[1] = q[1], o[2] = q[2];
      }
  }
  return a;
}

Animation MakeWavingTorus(uint32_t major, uint32_t minor, uint32_t frames) {
  Animation a;
  a.vertex_count = major * minor;
  a.frame_rate = 30.0;
  a.frame_rate_known = true;
  for (uint32_t i = 0; i < major; ++i)
    for (uint32_t j = 0; j < minor; ++j) {
      uint32_t i1 = (i + 1) % major, j1 = (j + 1) % minor;
      a.triangles.push_back({i * minor + j, i1 * minor + j, i1 * minor + j1});
      a.triangles.push_back({i * minor + j, i1 * minor + j1, i * minor + j1});
    }
  a.positions.resize(size_t(frames) * a.vertex_count * 3);
  const double R = 1.0, r = 0.35;
  for (uint32_t f = 0; f < frames; ++f) {
    const double t = double(f) / a.frame_rate;
    const double twist = 0.4 * std::sin(2 * kPi * 0.5 * t);
    for (uint32_t i = 0; i < major; ++i)
      for (uint32_t j = 0; j < minor; ++j) {
        const double u = 2 * kPi * i / major, v = 2 * kPi * j / minor;
        // The tube radius pulses with a wave travelling around the ring.
        const double rr = r * (1.0 + 0.25 * std::sin(3 * u - 2 * kPi * t));
        const double vv = v + twist * std::cos(u);
        const double x = (R + rr * std::cos(vv)) * std::cos(u);
        const double y = (R + rr * std::cos(vv)) * std::sin(u);
        const double z = rr * std::sin(vv) + 0.15 * std::sin(2 * u + 2 * kPi * t);
        float* p = a.frame(f) + 3 * size_t(i * minor + j);
        p[0] = float(x), p[1] = float(y), p[2] = float(z);
      }
  }
  return a;
}

Animation MakeGrid(uint32_t nx, uint32_t ny, double sx, double sy, double z, uint32_t frames) {
  Animation a;
  a.vertex_count = (nx + 1) * (ny + 1);
  for (uint32_t j = 0; j <= ny; ++j)
    for (uint32_t i = 0; i <= nx; ++i) {
      a.positions.push_back(float(sx * i / nx));
      a.positions.push_back(float(sy * j / ny));
      a.positions.push_back(float(z));
    }
  for (uint32_t j = 0; j < ny; ++j)
    for (uint32_t i = 0; i < nx; ++i) {
      uint32_t v = j * (nx + 1) + i;
      a.triangles.push_back({v, v + 1, v + nx + 2});
      a.triangles.push_back({v, v + nx + 2, v + nx + 1});
    }
  RepeatFrame0(&a, frames);
  return a;
}

Animation MakeSphere(uint32_t stacks, uint32_t slices, double radius, uint32_t frames) {
  Animation a;
  auto push = [&](double x, double y, double z) {
    a.positions.push_back(float(x));
    a.positions.push_back(float(y));
    a.positions.push_back(float(z));
  };
  push(0, 0, radius);  // north pole: vertex 0
  for (uint32_t s = 1; s < stacks; ++s)
    for (uint32_t k = 0; k < slices; ++k) {
      double th = kPi * s / stacks, ph = 2 * kPi * k / slices;
      push(radius * std::sin(th) * std::cos(ph), radius * std::sin(th) * std::sin(ph), radius * std::cos(th));
    }
  push(0, 0, -radius);  // south pole: last vertex
  a.vertex_count = uint32_t(a.positions.size() / 3);
  const uint32_t south = a.vertex_count - 1;
  auto ring = [&](uint32_t s, uint32_t k) { return 1 + (s - 1) * slices + (k % slices); };
  for (uint32_t k = 0; k < slices; ++k) a.triangles.push_back({0, ring(1, k), ring(1, k + 1)});
  for (uint32_t s = 1; s + 1 < stacks; ++s)
    for (uint32_t k = 0; k < slices; ++k) {
      a.triangles.push_back({ring(s, k), ring(s + 1, k), ring(s + 1, k + 1)});
      a.triangles.push_back({ring(s, k), ring(s + 1, k + 1), ring(s, k + 1)});
    }
  for (uint32_t k = 0; k < slices; ++k) a.triangles.push_back({south, ring(stacks - 1, k + 1), ring(stacks - 1, k)});
  RepeatFrame0(&a, frames);
  return a;
}

}  // namespace meshwave
