// The model file reader refuses broken files with a message naming the field.

#include "takeoff/recognize/model.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "takeoff/core/error.h"

namespace takeoff::recognize {
namespace {

using Json = nlohmann::ordered_json;

// The message of the InputError that reading `text` raises ("" when none).
std::string ReadError(const std::string& text) {
  try {
    ModelFromJson(text, "model.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Json Shipped() {
  const RecognizerModel* model = ShippedModel();
  EXPECT_NE(model, nullptr);
  return Json::parse(ModelToJson(*model));
}

TEST(ModelFromJson, NotJsonNamesTheFile) {
  EXPECT_NE(ReadError("{ not json").find("model.json: not JSON"), std::string::npos);
}

TEST(ModelFromJson, WrongFormatIsRefused) {
  Json j = Shipped();
  j["format"] = "takeoff-analysis";
  EXPECT_NE(ReadError(j.dump()).find(".format"), std::string::npos);
}

TEST(ModelFromJson, NegativeVarianceNamesTheState) {
  Json j = Shipped();
  j["states"][3]["variances"][0][5] = -1.0;
  EXPECT_NE(ReadError(j.dump()).find(".states[3].variances"), std::string::npos);
}

TEST(ModelFromJson, FeaturesOfAnotherBuildAreRefused) {
  Json j = Shipped();
  j["features"]["names"][2] = "com_speed";
  EXPECT_NE(ReadError(j.dump()).find(".features.names[2]"), std::string::npos);
}

TEST(ModelFromJson, ChainStateOutOfRangeIsRefused) {
  Json j = Shipped();
  j["chains"][0]["states"][0] = 100000;
  EXPECT_NE(ReadError(j.dump()).find(".chains[0].states"), std::string::npos);
}

TEST(ModelFromJson, LastChainMustBeTheGenericOne) {
  Json j = Shipped();
  j["chains"].erase(j["chains"].size() - 1);
  EXPECT_NE(ReadError(j.dump()).find("generic"), std::string::npos);
}

}  // namespace
}  // namespace takeoff::recognize
