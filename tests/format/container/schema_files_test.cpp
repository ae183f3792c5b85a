// The JSON of written archives against the schema files of format/spec/schema/ as they are on
// disk (not the copies built into the library), with no finding at all; and the README's
// example against them too.
#include <algorithm>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "format/container/archive_io.h"
#include "format/container/json_schema.h"
#include "tests/format/container/synthetic_archive.h"

namespace trillium::format {
namespace {

using nlohmann::json;
const std::filesystem::path kSpec = std::filesystem::path(TRILLIUM_SOURCE_DIR) / "format" / "spec";

SchemaSet load_schema_files() {
  SchemaSet set;
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(kSpec / "schema")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const json schema = json::parse(in);
    EXPECT_EQ(schema.value("$id", std::string()), e.path().filename().string());
    EXPECT_EQ(schema.value("$schema", std::string()),
              "https://json-schema.org/draft/2020-12/schema");
    set.add(schema);
    ++n;
  }
  EXPECT_GE(n, 15u);
  return set;
}

void expect_valid(const SchemaSet& set, const json& gltf) {
  Diagnostics d("archive", Diagnostics::Mode::kCollect);
  const std::string ext = std::string("/extensions/") + kExtensionName;
  EXPECT_TRUE(set.check("glTF.TRILLIUM_prt_relighting.schema.json",
                        gltf["extensions"][kExtensionName], ext, d));
  for (size_t i = 0; gltf.contains("bufferViews") && i < gltf["bufferViews"].size(); ++i) {
    EXPECT_TRUE(set.check("bufferView.TRILLIUM_prt_relighting.schema.json",
                          gltf["bufferViews"][i]["extensions"][kExtensionName],
                          "/bufferViews/" + std::to_string(i) + ext, d));
  }
  for (size_t i = 0; gltf.contains("materials") && i < gltf["materials"].size(); ++i) {
    EXPECT_TRUE(set.check("material.TRILLIUM_prt_relighting.schema.json",
                          gltf["materials"][i]["extensions"][kExtensionName],
                          "/materials/" + std::to_string(i) + ext, d));
  }
  for (size_t m = 0; gltf.contains("meshes") && m < gltf["meshes"].size(); ++m) {
    for (const auto& p : gltf["meshes"][m]["primitives"]) {
      EXPECT_TRUE(set.check("mesh.primitive.TRILLIUM_prt_relighting.schema.json",
                            p["extensions"][kExtensionName], "/meshes/" + std::to_string(m), d));
    }
  }
  for (const Finding& f : d.findings()) ADD_FAILURE() << format_finding("archive", f);
}

// Every integer of the extension has a maximum (and a minimum) in its schema, so no id or count
// reaches a reader unbounded; ids share glTFid's 0..2^20 - 1.
TEST(SchemaFiles, EveryIntegerHasARange) {
  size_t integers = 0;
  std::function<void(const json&, const std::string&)> walk = [&](const json& s,
                                                                  const std::string& where) {
    if (s.is_object()) {
      const auto type = s.find("type");
      if (type != s.end() &&
          (*type == "integer" || (type->is_array() && std::find(type->begin(), type->end(),
                                                                json("integer")) != type->end()))) {
        ++integers;
        EXPECT_TRUE(s.contains("maximum") && s["maximum"].is_number())
            << where << " has no maximum";
        EXPECT_TRUE(s.contains("minimum")) << where << " has no minimum";
      }
      for (const auto& [k, v] : s.items()) walk(v, where + "/" + k);
    } else if (s.is_array()) {
      for (size_t i = 0; i < s.size(); ++i) walk(s[i], where + "/" + std::to_string(i));
    }
  };
  for (const auto& e : std::filesystem::directory_iterator(kSpec / "schema")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    walk(json::parse(in), e.path().filename().string());
  }
  EXPECT_GE(integers, 19u);  // as of format 1.2
  std::ifstream in(kSpec / "schema" / "glTFid.schema.json");
  EXPECT_EQ(json::parse(in)["maximum"].get<int64_t>(), (int64_t{1} << 20) - 1);
}

TEST(SchemaFiles, WrittenArchivesValidateAgainstTheFilesOnDisk) {
  const SchemaSet set = load_schema_files();
  expect_valid(set, testing::glb_json(object_archive_bytes(testing::synthetic_object())));
  expect_valid(set, testing::glb_json(light_archive_bytes(testing::synthetic_light())));
  testing::SyntheticOptions o;
  o.encoding = Encoding::kFloat16;
  o.level = 2;
  expect_valid(set, testing::glb_json(object_archive_bytes(testing::synthetic_object(o))));
}

TEST(SchemaFiles, TheSchemasRejectWhatTheSpecForbids) {
  const SchemaSet set = load_schema_files();
  json gltf = testing::glb_json(object_archive_bytes(testing::synthetic_object()));
  json& ext = gltf["extensions"][kExtensionName];
  auto invalid = [&](const char* id, const json& v) {
    Diagnostics d("t", Diagnostics::Mode::kCollect);
    return !set.check(id, v, "", d);
  };
  json e = ext;
  e["coefficientSets"][0]["encoding"] = "snorm4";
  EXPECT_TRUE(invalid("glTF.TRILLIUM_prt_relighting.schema.json", e));
  e = ext;
  e["coefficientSets"][0].erase("rootScales");
  e["coefficientSets"][0]["encoding"] = "float32";
  EXPECT_TRUE(invalid("glTF.TRILLIUM_prt_relighting.schema.json", e))
      << "float sets carry no scales";
  e = ext;
  e["basis"]["areaChecksum"] = "XYZ";
  EXPECT_TRUE(invalid("glTF.TRILLIUM_prt_relighting.schema.json", e));
  e = ext;
  e["archive"] = "light";  // a light needs lighting
  EXPECT_TRUE(invalid("glTF.TRILLIUM_prt_relighting.schema.json", e));
  json bv = gltf["bufferViews"][0]["extensions"][kExtensionName];
  bv["compression"] = "zstd";
  bv.erase("decodedByteLength");
  EXPECT_TRUE(invalid("bufferView.TRILLIUM_prt_relighting.schema.json", bv));
}

// The README's example (the first ```json block) is a valid archive JSON.
TEST(SchemaFiles, TheReadmeExampleIsValid) {
  std::ifstream in(kSpec / "README.md");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  const size_t start = text.find("```json\n");
  ASSERT_NE(start, std::string::npos) << "README.md has no ```json example";
  const size_t end = text.find("```", start + 8);
  const json example = json::parse(text.substr(start + 8, end - start - 8));
  expect_valid(load_schema_files(), example);
}

// The fuzzers' dictionary (tests/fuzz/trillium.dict) names every property and every enumerated
// string of the schema files, so mutations can insert any key the extension has: a key added to
// a schema without a dictionary entry fails here.
void collect_names(const json& node, std::set<std::string>& out) {
  if (node.is_object()) {
    if (node.contains("properties") && node["properties"].is_object()) {
      for (const auto& [key, value] : node["properties"].items()) out.insert(key);
    }
    for (const char* word : {"enum", "const"}) {
      if (!node.contains(word)) continue;
      const json& e = node[word];
      for (const json& v : e.is_array() ? e : json::array({e})) {
        if (v.is_string()) out.insert(v.get<std::string>());
      }
    }
    for (const auto& [key, value] : node.items()) collect_names(value, out);
  } else if (node.is_array()) {
    for (const json& v : node) collect_names(v, out);
  }
}

TEST(SchemaFiles, TheFuzzDictionaryNamesEveryKeyAndEnumeration) {
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(kSpec / "schema")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    collect_names(json::parse(in), names);
  }
  EXPECT_GE(names.size(), 70u);
  std::ifstream in(std::filesystem::path(TRILLIUM_SOURCE_DIR) / "tests" / "fuzz" / "trillium.dict");
  ASSERT_TRUE(in) << "tests/fuzz/trillium.dict is missing";
  std::set<std::string> entries;  // the values of name="value" lines, \" unescaped
  for (std::string line; std::getline(in, line);) {
    const size_t q = line.find('"');
    if (line.empty() || line[0] == '#' || q == std::string::npos || line.back() != '"') continue;
    std::string value;
    for (size_t i = q + 1; i + 1 < line.size(); ++i) {
      if (line[i] == '\\' && line[i + 1] == '"') continue;  // \" is a quote
      value += line[i];
    }
    entries.insert(value);
  }
  for (const std::string& n : names) {
    EXPECT_TRUE(entries.count("\"" + n + "\"")) << "tests/fuzz/trillium.dict lacks \"" << n << "\"";
  }
}

}  // namespace
}  // namespace trillium::format
