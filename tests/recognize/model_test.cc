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

TEST(ModelFromJson, RobustEmissionCapRoundTripsAndMustNotBeNegative) {
  Json j = Shipped();
  j["emission_max_z"] = 2.5;
  const RecognizerModel m = ModelFromJson(j.dump(), "model.json");
  EXPECT_EQ(m.emission_max_z, 2.5);
  EXPECT_EQ(m.EmissionCap(), 6.25);
  EXPECT_EQ(Json::parse(ModelToJson(m))["emission_max_z"], 2.5);
  j["emission_max_z"] = -1.0;
  EXPECT_NE(ReadError(j.dump()).find(".emission_max_z"), std::string::npos);
  j.erase("emission_max_z");  // files from before the field: plain densities
  EXPECT_EQ(ModelFromJson(j.dump(), "model.json").emission_max_z, 0.0);
}

TEST(ModelFromJson, BoundaryShiftsRoundTripAndAreBounded) {
  Json j = Shipped();
  j["boundary_shift_s"] = {{"start", -0.05}, {"end", 0.1}};
  const RecognizerModel m = ModelFromJson(j.dump(), "model.json");
  EXPECT_EQ(m.start_shift_s, -0.05);
  EXPECT_EQ(m.end_shift_s, 0.1);
  EXPECT_EQ(Json::parse(ModelToJson(m))["boundary_shift_s"]["end"], 0.1);
  j["boundary_shift_s"]["end"] = 3.0;
  EXPECT_NE(ReadError(j.dump()).find(".boundary_shift_s.end"), std::string::npos);
  j["boundary_shift_s"].erase("end");
  EXPECT_NE(ReadError(j.dump()).find(".boundary_shift_s.end"), std::string::npos);
  j.erase("boundary_shift_s");  // files from before the field: no shift
  const RecognizerModel old = ModelFromJson(j.dump(), "model.json");
  EXPECT_EQ(old.start_shift_s, 0.0);
  EXPECT_EQ(old.end_shift_s, 0.0);
}

TEST(ModelFromJson, LastChainMustBeTheGenericOne) {
  Json j = Shipped();
  j["chains"].erase(j["chains"].size() - 1);
  EXPECT_NE(ReadError(j.dump()).find("generic"), std::string::npos);
}

}  // namespace
}  // namespace takeoff::recognize
