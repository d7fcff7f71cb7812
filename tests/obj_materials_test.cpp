// Materials of OBJ inputs (mtllib, usemtl, the .mtl library and its map_Kd):
// each usemtl group a part, as a glTF primitive is, so that the codec carries
// parts and materials in PART (format-spec 4.8); and the OBJ writer's library.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "../codec/io/file_bytes.h"
#include "../codec/io/mtl.h"
#include "meshwave/decoder.h"
#include "meshwave/encoder.h"
#include "meshwave/io.h"
#include "meshwave/procedural.h"
#include "test_support.h"

namespace meshwave {
namespace {

using test::TempDir;
using test::WriteText;

TEST(Mtl, ReadsTheFactorsGltfKeeps) {
  Result<std::vector<io::MtlEntry>> lib = io::ParseMtl(
      "# a library\nKd 1 1 1\nnewmtl skin tone\nKd 0.8 0.5 0.25\nd 0.5\nKe 0 0.1 0\nNs 250\nmap_Kd -bm 1 skin.png\n"
      "newmtl metal\nKd 2 -1 0.5\nTr 0.25\nPm 0.75\nPr 0.125\nillum 2\nmap_Kd my texture.jpg\n"
      "newmtl plain\n",
      "lib.mtl");
  ASSERT_TRUE(lib.ok()) << lib.status().ToString();
  ASSERT_EQ(lib->size(), 3u);
  const Material& a = (*lib)[0].material;
  EXPECT_EQ(a.name, "skin tone");
  EXPECT_EQ(a.base_color, (std::array<float, 4>{0.8f, 0.5f, 0.25f, 0.5f}));
  EXPECT_EQ(a.alpha_mode, Material::Alpha::kBlend);
  EXPECT_EQ(a.emissive, (std::array<float, 3>{0, 0.1f, 0}));
  EXPECT_EQ(a.metallic, 0.f);
  EXPECT_FLOAT_EQ(a.roughness, 1 - std::sqrt(0.25f));  // from Ns
  EXPECT_EQ((*lib)[0].texture, "skin.png");             // after the options
  const Material& b = (*lib)[1].material;
  EXPECT_EQ(b.base_color, (std::array<float, 4>{1, 0, 0.5f, 0.75f}));  // clamped; Tr is 1 - d
  EXPECT_EQ(b.metallic, 0.75f);
  EXPECT_EQ(b.roughness, 0.125f);
  EXPECT_EQ((*lib)[1].texture, "my texture.jpg");
  const Material& c = (*lib)[2].material;
  EXPECT_EQ(c.base_color, (std::array<float, 4>{1, 1, 1, 1}));
  EXPECT_EQ(c.metallic, 0.f);
  EXPECT_EQ(c.roughness, 1.f);
  EXPECT_EQ(c.alpha_mode, Material::Alpha::kOpaque);

  Result<std::vector<io::MtlEntry>> bad = io::ParseMtl("newmtl a\nKd 1 x 1\n", "bad.mtl");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.mtl line 2"), std::string::npos) << bad.status().message();
  Result<std::vector<io::MtlEntry>> nan = io::ParseMtl("newmtl a\nd nan\n", "nan.mtl");
  EXPECT_FALSE(nan.ok());
}

TEST(Mtl, WritesUniqueNamesAndReadsBack) {
  Material a, b, c;
  a.name = "m", a.base_color = {0.1f, 0.2f, 0.3f, 0.4f}, a.metallic = 0.5f, a.roughness = 0.6f, a.emissive = {0.7f, 0, 0};
  a.base_color_texture = true;
  b.name = "m";  // a repeat
  c.name = "";
  std::vector<std::string> names;
  const std::string text = io::MtlText({a, b, c}, "t.png", &names);
  EXPECT_EQ(names, (std::vector<std::string>{"m", "m_1", "_2"}));
  Result<std::vector<io::MtlEntry>> back = io::ParseMtl(text, "w.mtl");
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  ASSERT_EQ(back->size(), 3u);
  EXPECT_EQ((*back)[0].material.base_color, a.base_color);
  EXPECT_EQ((*back)[0].material.metallic, a.metallic);
  EXPECT_EQ((*back)[0].material.roughness, a.roughness);
  EXPECT_EQ((*back)[0].material.emissive, a.emissive);
  EXPECT_EQ((*back)[0].texture, "t.png");
  EXPECT_EQ((*back)[1].texture, "");  // b does not use the texture
}

// Two squares side by side sharing an edge (positions 2 and 5), each its own
// material; faces before any usemtl make a part of their own.
constexpr const char* kTwoMaterials =
    "mtllib two.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nv 5 5 5\n"
    "f 1 2 3\ng left\nusemtl red\nf 1 3 4\ng\nusemtl green\nf 2 5 6\nf 2 6 3\n";

TEST(ObjMaterials, EachUsemtlGroupIsAPartWithItsOwnVertices) {
  Result<io::MeshFile> m = io::ParseObj(kTwoMaterials, "two.obj", ReadLimits{});
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m->part_materials, (std::vector<std::string>{"", "red", "green"}));
  EXPECT_EQ(m->part_names, (std::vector<std::string>{"", "left", "green"}));
  EXPECT_EQ(m->material_libraries, (std::vector<std::string>{"two.mtl"}));
  // Part 0: positions 1 2 3 and the unused 7; part 1: 1 3 4; part 2: 2 3 5 6.
  EXPECT_EQ(m->part_vertex_begin, (std::vector<uint32_t>{0, 4, 7, 11}));
  EXPECT_EQ(m->part_triangle_begin, (std::vector<uint32_t>{0, 1, 2, 4}));
  EXPECT_EQ(m->position_of, (std::vector<uint32_t>{0, 1, 2, 6, 0, 2, 3, 1, 2, 4, 5}));
  ASSERT_EQ(m->triangles.size(), 4u);
  EXPECT_EQ(m->triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m->triangles[1], (Triangle{4, 5, 6}));
  EXPECT_EQ(m->triangles[2], (Triangle{7, 9, 10}));
  EXPECT_EQ(m->triangles[3], (Triangle{7, 10, 8}));
  EXPECT_TRUE(m->uv.empty());
  // Without usemtl there are no parts (g alone does not make one).
  Result<io::MeshFile> plain = io::ParseObj("v 0 0 0\nv 1 0 0\nv 0 1 0\ng a\nf 1 2 3\n", "p.obj", ReadLimits{});
  ASSERT_TRUE(plain.ok());
  EXPECT_TRUE(plain->part_materials.empty());
  EXPECT_TRUE(plain->position_of.empty());
}

TEST(ObjMaterials, TheLibraryAndItsTextureComeAlong) {
  TempDir dir;
  WriteText(dir.path("two.obj"), kTwoMaterials);
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "not really an image";
  std::filesystem::create_directories(dir.path("tex"));
  WriteText(dir.path("tex/red.png"), png);
  WriteText(dir.path("two.mtl"), "newmtl green\nKd 0 1 0\nnewmtl red\nKd 1 0 0\nmap_Kd tex/red.png\n");
  Result<Animation> a = ReadAnimation(dir.path("two.obj"));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->parts.size(), 3u);
  EXPECT_EQ(a->parts[1].name, "left");
  EXPECT_EQ(a->parts[0].material, -1);
  EXPECT_EQ(a->parts[1].material, 0);
  EXPECT_EQ(a->parts[2].material, 1);
  EXPECT_EQ(a->parts[2].first_vertex, 7u);
  EXPECT_EQ(a->parts[2].vertex_count, 4u);
  EXPECT_EQ(a->parts[2].first_triangle, 2u);
  EXPECT_EQ(a->parts[2].triangle_count, 2u);
  ASSERT_EQ(a->materials.size(), 2u);
  EXPECT_EQ(a->materials[0].name, "red");
  EXPECT_EQ(a->materials[0].base_color, (std::array<float, 4>{1, 0, 0, 1}));
  EXPECT_TRUE(a->materials[0].base_color_texture);
  EXPECT_FALSE(a->materials[1].base_color_texture);
  EXPECT_EQ(a->texture.mime_type, "image/png");
  EXPECT_EQ(std::string(a->texture.bytes.begin(), a->texture.bytes.end()), png);

  // Without the library the materials keep their names, at the defaults.
  std::filesystem::remove(dir.path("two.mtl"));
  Result<Animation> bare = ReadAnimation(dir.path("two.obj"));
  ASSERT_TRUE(bare.ok()) << bare.status().ToString();
  ASSERT_EQ(bare->materials.size(), 2u);
  EXPECT_EQ(bare->materials[1].name, "green");
  EXPECT_EQ(bare->materials[1].base_color, (std::array<float, 4>{1, 1, 1, 1}));
  EXPECT_TRUE(bare->texture.empty());
  // A map_Kd that names a directory gives no texture (the reader refuses to
  // read a directory as a file; a fuzzer found it throwing instead).
  WriteText(dir.path("two.mtl"), "newmtl red\nmap_Kd -bm 1 .\n");
  Result<Animation> folder = ReadAnimation(dir.path("two.obj"));
  ASSERT_TRUE(folder.ok()) << folder.status().ToString();
  EXPECT_TRUE(folder->texture.empty());
  Result<std::string> bytes = io::ReadFileBytes(dir.path());
  ASSERT_FALSE(bytes.ok());
  EXPECT_NE(bytes.status().message().find("a directory"), std::string::npos) << bytes.status().message();
  // A malformed library is an error naming it.
  WriteText(dir.path("two.mtl"), "newmtl red\nKd 1 0\n");
  Result<Animation> bad = ReadAnimation(dir.path("two.obj"));
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("two.mtl line 2"), std::string::npos) << bad.status().message();
}

TEST(ObjMaterials, WrittenAndReadBackWithTheSameParts) {
  const Animation input = MakeTorusParts(3);
  TempDir dir;
  ASSERT_TRUE(WriteAnimation(input, dir.path("out/")).ok());
  EXPECT_TRUE(std::filesystem::exists(dir.path("out/materials.mtl")));
  Result<Animation> back = ReadAnimation(dir.path("out"));
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->positions, input.positions);
  EXPECT_EQ(back->triangles, input.triangles);
  ASSERT_EQ(back->parts.size(), input.parts.size());
  for (size_t q = 0; q < input.parts.size(); ++q) {
    EXPECT_EQ(back->parts[q].name, input.parts[q].name);
    EXPECT_EQ(back->parts[q].first_vertex, input.parts[q].first_vertex);
    EXPECT_EQ(back->parts[q].vertex_count, input.parts[q].vertex_count);
    EXPECT_EQ(back->parts[q].first_triangle, input.parts[q].first_triangle);
    EXPECT_EQ(back->parts[q].material, input.parts[q].material);
  }
  ASSERT_EQ(back->materials.size(), input.materials.size());
  for (size_t k = 0; k < input.materials.size(); ++k) {
    // What MTL holds, exactly; double-sidedness and alpha masks it has no words for.
    EXPECT_EQ(back->materials[k].name, input.materials[k].name);
    EXPECT_EQ(back->materials[k].base_color, input.materials[k].base_color);
    EXPECT_EQ(back->materials[k].metallic, input.materials[k].metallic);
    EXPECT_EQ(back->materials[k].roughness, input.materials[k].roughness);
    EXPECT_EQ(back->materials[k].emissive, input.materials[k].emissive);
    EXPECT_EQ(back->materials[k].alpha_mode, input.materials[k].alpha_mode);
  }
  // Frames that change their groups are refused.
  std::ifstream in(dir.path("out/frame_00000.obj"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t at = text.find("usemtl blue");
  ASSERT_NE(at, std::string::npos);
  WriteText(dir.path("out/frame_00005.obj"), text.substr(0, at) + "usemtl red" + text.substr(at + 11));
  Result<Animation> changed = ReadAnimation(dir.path("out"));
  ASSERT_FALSE(changed.ok());
  EXPECT_NE(changed.status().message().find("frame_00005.obj (frame 5)"), std::string::npos) << changed.status().message();
}

TEST(ObjMaterials, TheCodecCarriesThePartsOfAnObjSequence) {
  TempDir dir;
  ASSERT_TRUE(WriteAnimation(MakeTorusParts(3), dir.path("seq/")).ok());
  Result<Animation> input = ReadAnimation(dir.path("seq"));
  ASSERT_TRUE(input.ok()) << input.status().ToString();
  EncoderSettings s;
  s.mode = EncodeMode::kVertexHierarchy;
  s.auto_mode = false;
  s.rate_bpvf = 24;
  s.vertex_base_vertices = 24;
  Result<std::vector<uint8_t>> bytes = Encoder(s).Encode(*input);
  ASSERT_TRUE(bytes.ok()) << bytes.status().ToString();
  EXPECT_TRUE(test::FindChunk(*bytes, "PART"));
  DecodeOptions o;
  o.original_connectivity = true;
  Result<Animation> out = Decoder(o).Decode(*bytes);
  ASSERT_TRUE(out.ok()) << out.status().ToString();
  ASSERT_EQ(out->parts.size(), input->parts.size());
  for (size_t q = 0; q < input->parts.size(); ++q) {
    EXPECT_EQ(out->parts[q].name, input->parts[q].name);
    EXPECT_EQ(out->parts[q].vertex_count, input->parts[q].vertex_count);
    EXPECT_EQ(out->parts[q].triangle_count, input->parts[q].triangle_count);
    EXPECT_EQ(out->parts[q].material, input->parts[q].material);
  }
  EXPECT_EQ(out->materials, input->materials);
  // And written as OBJ again, the same groups.
  ASSERT_TRUE(WriteAnimation(*out, dir.path("dec/")).ok());
  Result<Animation> again = ReadAnimation(dir.path("dec"));
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  ASSERT_EQ(again->parts.size(), input->parts.size());
  EXPECT_EQ(again->materials, input->materials);
}

}  // namespace
}  // namespace meshwave
