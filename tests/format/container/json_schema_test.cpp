// The JSON Schema subset checker, keyword by keyword, on schemas with known answers.
#include "format/container/json_schema.h"

#include <gtest/gtest.h>

#include "format/container/json_io.h"

namespace trillium::format {
namespace {

using nlohmann::json;

struct Result {
  bool valid;
  std::vector<std::string> codes;
};

Result check(const json& schema, const json& value, SchemaCheckOptions o = {}) {
  SchemaSet set;
  json s = schema;
  s["$id"] = "t.schema.json";
  set.add(s);
  Diagnostics d("t", Diagnostics::Mode::kCollect);
  Result r{set.check("t.schema.json", value, "/x", d, o), {}};
  for (const Finding& f : d.findings()) r.codes.push_back(f.code);
  return r;
}

TEST(JsonSchema, TypesEnumsAndConst) {
  EXPECT_TRUE(check({{"type", "integer"}}, 3).valid);
  EXPECT_TRUE(check({{"type", "integer"}}, 3.0).valid);  // integral numbers are integers
  EXPECT_FALSE(check({{"type", "integer"}}, 3.5).valid);
  EXPECT_EQ(check({{"type", "integer"}}, "3").codes, std::vector<std::string>{"TRL_SCHEMA_TYPE"});
  EXPECT_TRUE(check({{"type", json::array({"string", "null"})}}, nullptr).valid);
  EXPECT_TRUE(check({{"enum", {"a", "b"}}}, "b").valid);
  EXPECT_EQ(check({{"enum", {"a", "b"}}}, "c").codes, std::vector<std::string>{"TRL_SCHEMA_VALUE"});
  EXPECT_FALSE(check({{"const", 1}}, 2).valid);
}

TEST(JsonSchema, NumbersAndStrings) {
  const json range = {{"minimum", 0}, {"maximum", 8}, {"exclusiveMaximum", 8}};
  EXPECT_TRUE(check(range, 0).valid);
  EXPECT_FALSE(check(range, 8).valid);
  EXPECT_FALSE(check(range, -1).valid);
  EXPECT_TRUE(check({{"exclusiveMinimum", 0}}, 0.001).valid);
  EXPECT_FALSE(check({{"exclusiveMinimum", 0}}, 0).valid);
  EXPECT_FALSE(check({{"multipleOf", 4}}, 6).valid);
  const json hex = {{"type", "string"}, {"pattern", "^[0-9a-f]{4}$"}, {"maxLength", 4}};
  EXPECT_TRUE(check(hex, "09af").valid);
  EXPECT_EQ(check(hex, "09aF").codes, std::vector<std::string>{"TRL_SCHEMA_PATTERN"});
  EXPECT_FALSE(check({{"minLength", 2}}, "\xc3\xa9").valid);  // one code point, two bytes
  // Long strings never reach the regular expression engine.
  EXPECT_FALSE(check({{"pattern", "^a*$"}}, std::string(100000, 'a')).valid);
}

TEST(JsonSchema, ObjectsAndArrays) {
  const json obj = {{"type", "object"},
                    {"properties", {{"a", {{"type", "integer"}}}, {"b", {{"type", "string"}}}}},
                    {"required", {"a"}}};
  EXPECT_TRUE(check(obj, {{"a", 1}}).valid);
  const Result missing = check(obj, {{"b", "x"}});
  EXPECT_FALSE(missing.valid);
  EXPECT_EQ(missing.codes, std::vector<std::string>{"TRL_SCHEMA_REQUIRED"});
  // Unknown properties are findings, never invalid; their severity is the caller's choice.
  const Result extra = check(obj, {{"a", 1}, {"c", 2}, {"extras", {}}});
  EXPECT_TRUE(extra.valid);
  EXPECT_EQ(extra.codes, std::vector<std::string>{"TRL_UNEXPECTED_PROPERTY"});
  SchemaCheckOptions quiet;
  quiet.report_unknown_properties = false;
  EXPECT_TRUE(check(obj, {{"a", 1}, {"c", 2}}, quiet).codes.empty());
  EXPECT_FALSE(check({{"additionalProperties", false}}, {{"z", 1}}).valid);
  const json arr = {{"type", "array"},
                    {"items", {{"type", "number"}}},
                    {"minItems", 2},
                    {"maxItems", 3},
                    {"uniqueItems", true}};
  EXPECT_TRUE(check(arr, {1, 2}).valid);
  EXPECT_FALSE(check(arr, {1}).valid);
  EXPECT_FALSE(check(arr, {1, 2, 3, 4}).valid);
  EXPECT_FALSE(check(arr, {1, 1}).valid);
  EXPECT_FALSE(check(arr, {1, "2"}).valid);
}

TEST(JsonSchema, CombinatorsAndReferences) {
  const json one = {{"oneOf", {{{"type", "integer"}}, {{"minimum", 5}}}}};
  EXPECT_TRUE(check(one, 3).valid);
  EXPECT_FALSE(check(one, 7).valid);  // matches both
  EXPECT_TRUE(check({{"anyOf", {{{"type", "string"}}, {{"type", "integer"}}}}}, 2).valid);
  EXPECT_FALSE(check({{"not", {{"type", "integer"}}}}, 2).valid);
  const json cond = {{"if", {{"required", {"k"}}, {"properties", {{"k", {{"const", "x"}}}}}}},
                     {"then", {{"required", {"y"}}}},
                     {"else", {{"required", {"z"}}}}};
  EXPECT_TRUE(check(cond, {{"k", "x"}, {"y", 1}}).valid);
  EXPECT_FALSE(check(cond, {{"k", "x"}, {"z", 1}}).valid);
  EXPECT_TRUE(check(cond, {{"k", "w"}, {"z", 1}}).valid);
  const json defs = {{"$defs", {{"pos", {{"type", "integer"}, {"minimum", 0}}}}},
                     {"type", "array"},
                     {"items", {{"$ref", "#/$defs/pos"}}}};
  EXPECT_TRUE(check(defs, {0, 3}).valid);
  EXPECT_FALSE(check(defs, {0, -3}).valid);

  SchemaSet set;
  set.add({{"$id", "id.schema.json"}, {"type", "integer"}, {"minimum", 0}});
  set.add({{"$id", "user.schema.json"},
           {"type", "object"},
           {"properties", {{"i", {{"$ref", "id.schema.json"}}}}}});
  Diagnostics d("t", Diagnostics::Mode::kCollect);
  EXPECT_TRUE(set.check("user.schema.json", {{"i", 4}}, "", d));
  EXPECT_FALSE(set.check("user.schema.json", {{"i", -4}}, "", d));
  ASSERT_EQ(d.findings().size(), 1u);
  EXPECT_EQ(d.findings()[0].pointer, "/i");
}

TEST(JsonSchema, RefusesKeywordsOutsideTheSubset) {
  SchemaSet set;
  EXPECT_THROW(set.add({{"$id", "a.json"}, {"format", "uri"}}), std::invalid_argument);
  EXPECT_THROW(
      set.add({{"$id", "b.json"}, {"properties", {{"x", {{"dependentSchemas", json::object()}}}}}}),
      std::invalid_argument);
  EXPECT_THROW(set.add({{"type", "object"}}), std::invalid_argument);  // no $id
}

TEST(JsonSchema, EmbeddedSchemasAreAllThere) {
  const SchemaSet& s = SchemaSet::embedded();
  for (const char* id :
       {"glTF.TRILLIUM_prt_relighting.schema.json", "basis.schema.json",
        "coefficientSet.schema.json", "coefficientBand.schema.json",
        "visibilityTexture.schema.json", "brdfLobe.schema.json", "viewGrid.schema.json",
        "weightTexture.schema.json", "lighting.schema.json", "rotationTable.schema.json",
        "prefilteredEnvironment.schema.json", "material.TRILLIUM_prt_relighting.schema.json",
        "mesh.primitive.TRILLIUM_prt_relighting.schema.json",
        "bufferView.TRILLIUM_prt_relighting.schema.json", "glTFid.schema.json"}) {
    EXPECT_TRUE(s.contains(id)) << id;
  }
}

// The one checked path of integers: integral values within the range, whatever the JSON number
// type; nothing that does not fit is converted.
TEST(CheckedInteger, TakesIntegralValuesInRangeOnly) {
  using nlohmann::json;
  EXPECT_EQ(checked_integer(json(3), 0, 10), 3);
  EXPECT_EQ(checked_integer(json(3.0), 0, 10), 3);  // an integer in JSON Schema
  EXPECT_EQ(checked_integer(json(-4), -5, 0), -4);
  EXPECT_EQ(checked_integer(json(uint64_t{1} << 40), 0, int64_t{1} << 44), int64_t{1} << 40);
  EXPECT_EQ(checked_integer(json::parse("9007199254740993"), 0, INT64_MAX), 9007199254740993);
  EXPECT_FALSE(checked_integer(json(3.5), 0, 10));
  EXPECT_FALSE(checked_integer(json(11), 0, 10));
  EXPECT_FALSE(checked_integer(json(-1), 0, 10));
  EXPECT_FALSE(checked_integer(json(1e19), 0, INT64_MAX));
  EXPECT_FALSE(checked_integer(json(-1e19), INT64_MIN, INT64_MAX));
  EXPECT_FALSE(checked_integer(json(1e300), 0, INT64_MAX));
  EXPECT_FALSE(checked_integer(json(INFINITY), 0, INT64_MAX));  // (JSON text cannot hold it)
  EXPECT_FALSE(checked_integer(json(~uint64_t{0}), 0, INT64_MAX));
  EXPECT_FALSE(checked_integer(json("3"), 0, 10));
  EXPECT_FALSE(checked_integer(json(true), 0, 10));
  EXPECT_FALSE(checked_integer(json(nullptr), 0, 10));
  // JsonFields reports with the pointer and the range.
  Diagnostics d("f", Diagnostics::Mode::kCollect);
  JsonFields f(d);
  int64_t out = 7;
  EXPECT_FALSE(f.integer_value(json(1e19), "/x", 0, 1048575, &out));
  EXPECT_EQ(out, 7);
  ASSERT_EQ(d.findings().size(), 1u);
  EXPECT_EQ(d.findings()[0].code, "TRL_JSON_TYPE");
  EXPECT_EQ(d.findings()[0].pointer, "/x");
  EXPECT_NE(d.findings()[0].message.find("[0, 1048575]"), std::string::npos)
      << d.findings()[0].message;
}

}  // namespace
}  // namespace trillium::format
