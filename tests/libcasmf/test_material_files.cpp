// Material files: the paper's tables load; every validation rule rejects a bad file with a
// message that names the file and the key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "casmf/io/input_error.hpp"
#include "casmf/io/json_reader.hpp"
#include "casmf/io/material.hpp"

using namespace casmf;
using nlohmann::json;

namespace {
json table1() {
  return read_json_file(std::string(CASMF_DATA_DIR) + "/params/table1.json");
}

struct Bad {
  const char* what;
  json patch;          // merge patch applied to table1
  const char* key;     // the key the message must name
  const char* phrase;  // and a phrase of what was expected
};

std::string message_for(const json& j) {
  try {
    material_from_json(j, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MaterialFiles, PaperTablesLoadInSi) {
  for (const char* t : {"table1", "table2", "table3", "table5_clay", "table5_sand"}) {
    const Material m = load_material(std::string(CASMF_DATA_DIR) + "/params/" + t + ".json");
    EXPECT_FALSE(m.source.empty()) << t;
    EXPECT_GT(m.params.Ki, 1e6) << t << ": Ki in Pa";
  }
  const Material sand = load_material(std::string(CASMF_DATA_DIR) + "/params/table5_sand.json");
  EXPECT_DOUBLE_EQ(sand.params.rc, 108.0);
  EXPECT_DOUBLE_EQ(*sand.initial.e0, 1.0);  // porosity 0.5
  EXPECT_DOUBLE_EQ(sand.params.beta, 1.2e-8);
  EXPECT_TRUE(sand.thermal.has_value());
  EXPECT_TRUE(sand.permeability.has_value());
  EXPECT_DOUBLE_EQ(sand.n_over_Kl, 2.57e-7);
  const Material t1 = load_material(std::string(CASMF_DATA_DIR) + "/params/table1.json");
  EXPECT_DOUBLE_EQ(t1.params.p_min, 1e3);  // default
  EXPECT_EQ(t1.params.subloading_form, SubloadingForm::apex);
}

TEST(MaterialFiles, RoundTripThroughJson) {
  const Material a = material_from_json(table1(), "t1");
  const Material b = material_from_json(material_to_json(a), "t1 again");
  EXPECT_EQ(a.params.M, b.params.M);
  EXPECT_EQ(*a.initial.p0, *b.initial.p0);
}

class BadMaterial : public ::testing::TestWithParam<Bad> {};

TEST_P(BadMaterial, MessageNamesFileAndKey) {
  const Bad& b = GetParam();
  json j = table1();
  j.merge_patch(b.patch);
  const std::string msg = message_for(j);
  ASSERT_FALSE(msg.empty()) << b.what << ": accepted";
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_NE(msg.find(b.key), std::string::npos) << b.what << ": " << msg;
  EXPECT_NE(msg.find(b.phrase), std::string::npos) << b.what << ": " << msg;
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, BadMaterial,
    ::testing::Values(
        Bad{"missing key", {{"kappa", nullptr}}, "kappa", "missing"},
        Bad{"unknown key", {{"lambda", 0.2}}, "lambda", "unknown key"},
        Bad{"wrong type", {{"M", "0.75"}}, "M", "expected"},
        Bad{"negative modulus", {{"Ki", -1.0}}, "Ki", "non-negative"},
        Bad{"nu too large", {{"nu", 0.5}}, "nu", "(-1, 0.5)"},
        Bad{"nu too small", {{"nu", -1.2}}, "nu", "(-1, 0.5)"},
        Bad{"lambda0 <= kappa", {{"lambda0", 0.04}}, "lambda0", "lambda0 > kappa"},
        Bad{"r lambda0 too small", {{"r", 0.1}}, "r", "r * lambda0 > max(kappa, kappa_s)"},
        Bad{"rc <= 1", {{"rc", 1.0}}, "rc", "rc > 1"},
        Bad{"nc < 1", {{"nc", 0.5}}, "nc", "nc >= 1"}, Bad{"M <= 0", {{"M", 0.0}}, "M", "positive"},
        Bad{"Pr <= 0", {{"Pr", -5.0}}, "Pr", "Pa"}, Bad{"R0 <= 0", {{"R0", 0.0}}, "R0", "positive"},
        Bad{"beta < 0", {{"beta", -1e-6}}, "beta", "1/Pa"},
        Bad{"kt < 0", {{"kt", -0.1}}, "kt", "non-negative"},
        Bad{"p_min <= 0", {{"p_min", 0.0}}, "p_min", "Pa"},
        Bad{"gc <= 0", {{"sfcc", {{"gc", 0.0}}}}, "sfcc.gc", "positive"},
        Bad{"ga <= 0", {{"sfcc", {{"ga", -1.0}}}}, "sfcc.ga", "1/Pa"},
        Bad{"Simax > 1", {{"sfcc", {{"Simax", 1.5}}}}, "sfcc.Simax", "(0, 1]"},
        Bad{"unknown curve", {{"sfcc", {{"type", "brooks_corey"}}}}, "sfcc.type", "van_genuchten"},
        Bad{"curve key of another curve", {{"sfcc", {{"W", 1.0}}}}, "sfcc.W", "unknown key"},
        Bad{"fixed Sr out of range",
            {{"sfcc",
              {{"type", "fixed"},
               {"Sr", 1.2},
               {"ga", nullptr},
               {"gn", nullptr},
               {"gc", nullptr},
               {"Simax", nullptr}}}},
            "sfcc.Sr",
            "(0, 1]"},
        Bad{"temperature without unit", {{"Tf_C", nullptr}, {"Tf", 0.0}}, "Tf", "_C"},
        Bad{"bad flow rule", {{"flow_rule", "normal"}}, "flow_rule", "rowe"},
        Bad{"bad subloading form", {{"subloading_form", "scaled"}}, "subloading_form", "apex"},
        Bad{"subloading not boolean", {{"subloading", 1}}, "subloading", "true or false"},
        Bad{"wrong model", {{"model", "mcc"}}, "model", "casm-f"},
        Bad{"latent heat <= 0", {{"Lf", 0.0}}, "Lf", "J/kg"},
        Bad{"thermal conductivity <= 0",
            {{"thermal",
              {{"lambda_s", -1.0},
               {"lambda_l", 0.6},
               {"lambda_i", 2.2},
               {"c_s", 800},
               {"c_l", 4190},
               {"c_i", 2095},
               {"rho_s", 2650},
               {"rho_l", 1000}}}},
            "thermal.lambda_s",
            "W/m/K"},
        Bad{"permeability <= 0",
            {{"hydraulic", {{"k0", 0.0}, {"e0_k", 1.0}, {"Ck", 2.0}}}},
            "hydraulic.k0",
            "m/s"},
        Bad{"OCR < 1", {{"initial_state", {{"OCR", 0.5}}}}, "initial_state.OCR", "OCR >= 1"},
        Bad{"negative p0", {{"initial_state", {{"p0", -1.0}}}}, "initial_state.p0", "Pa"}));

TEST(MaterialFiles, SyntaxErrorNamesTheFile) {
  try {
    load_material(std::string(CASMF_DATA_DIR) + "/does_not_exist.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}
