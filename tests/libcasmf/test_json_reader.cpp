// JsonReader::choice: a string among named choices, as its index; the messages name the file,
// the key, the choices and what was given.
#include <gtest/gtest.h>

#include "casmf/io/json_reader.hpp"

namespace {

using casmf::InputError;
using casmf::JsonReader;

std::string message_of(const JsonReader& r, const std::string& k,
                       const std::vector<std::string>& names) {
  try {
    r.choice(k, names);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JsonReader, ChoiceGivesTheIndexOfTheName) {
  const nlohmann::json j = {{"flow", "associated"}, {"mix", "c"}};
  const JsonReader r(j, "f.json");
  EXPECT_EQ(r.choice("flow", {"rowe", "associated"}), 1u);
  EXPECT_EQ(r.choice("mix", {"a", "b", "c"}), 2u);
  EXPECT_EQ(r.choice("absent", {"a", "b"}, "b"), 1u);
  EXPECT_EQ(r.choice("flow", {"rowe", "associated"}, "rowe"), 1u);  // given beats the fallback
}

TEST(JsonReader, ChoiceMessagesNameFileKeyAndChoices) {
  const nlohmann::json j = {{"flow", "rowee"}, {"n", 3}};
  const JsonReader r(j, "f.json", "material");
  const std::string bad = message_of(r, "flow", {"rowe", "associated"});
  EXPECT_NE(bad.find("f.json"), std::string::npos) << bad;
  EXPECT_NE(bad.find("material.flow"), std::string::npos) << bad;
  EXPECT_NE(bad.find("expected \"rowe\" or \"associated\", got \"rowee\""), std::string::npos)
      << bad;
  const std::string three = message_of(r, "flow", {"a", "b", "c"});
  EXPECT_NE(three.find("expected \"a\", \"b\" or \"c\""), std::string::npos) << three;
  const std::string missing = message_of(r, "absent", {"x", "y"});
  EXPECT_NE(missing.find("missing"), std::string::npos) << missing;
  EXPECT_NE(missing.find("\"x\" or \"y\""), std::string::npos) << missing;
  EXPECT_NE(message_of(r, "n", {"x", "y"}).find("material.n"), std::string::npos);
}

}  // namespace
