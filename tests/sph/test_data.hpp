// Test helpers shared by the scene tests: paths and JSON files under data/, and inputs that must
// be refused with a message naming the key.
#pragma once
#include <gtest/gtest.h>

#include <exception>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace casmf::sph::test {

inline std::string data_path(const std::string& rel) {
  return std::string(CASMF_DATA_DIR) + "/" + rel;
}

inline nlohmann::json read_data_json(const std::string& rel) {
  std::ifstream f(data_path(rel));
  return nlohmann::json::parse(f, nullptr, true, true);
}

// f must throw an E whose message names `key`.
template <class E = std::exception>
void expect_error_naming(const std::function<void()>& f, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "accepted a bad " << key;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

}  // namespace casmf::sph::test
