// `handeye bench --quick --summary` end to end, with the fewest trials: the JSON line has every
// headline key, the numbers are sane (finite, positive, ratios not below the bound by more than
// small-sample luck), and the report files are written.
#include <unistd.h>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/run_command.hpp"
#include "support/skip.hpp"

using handeye::test::run_command;

TEST_CASE("handeye bench --quick --summary prints the headline JSON line") {
  const std::filesystem::path exe = std::filesystem::path(HANDEYE_BINARY_DIR) / "server/handeye";
  if (!std::filesystem::exists(exe)) HANDEYE_SKIP("the handeye executable is not built");
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("handeye_bench_test_" + std::to_string(::getpid()));
  int status = -1;
  const std::string text =
      run_command(exe.string() + " bench --quick --summary --trials 2 --seed 3 --out " +
                      out.string() + " 2>/dev/null",
                  status);
  REQUIRE(status == 0);
  const std::size_t last = text.find_last_of('{');
  REQUIRE(last != std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(text.substr(last));
  for (const char* k :
       {"crlb_ratio_translation", "crlb_ratio_rotation", "gross_crlb_ratio_translation",
        "ebar_paper_pipeline_mm", "ebar_ours_mm", "peach_median_error_mm"}) {
    INFO(k);
    REQUIRE(j.contains(k));
  }
  for (const char* k :
       {"crlb_ratio_translation", "crlb_ratio_rotation", "gross_crlb_ratio_translation"}) {
    INFO(k << " = " << j[k]);
    REQUIRE(j[k].is_number());
    // Two trials estimate an RMS loosely, but an estimator 3x below the bound is a broken bound.
    CHECK(j[k].get<double>() > 0.3);
    CHECK(j[k].get<double>() < 50.0);
  }
  // The error of the lookup bias alone: the simulated TOF's wiggling and amplitude bias reach
  // a few mm, so the floor is mm-scale, never zero and never absurd.
  for (const char* k : {"bias_floor_translation_mm", "bias_floor_rotation_deg"}) {
    INFO(k);
    REQUIRE(j.contains(k));
    REQUIRE(j[k].is_number());
    CHECK(j[k].get<double>() > 0.0);
  }
  CHECK(j["bias_floor_translation_mm"].get<double>() < 20.0);
  CHECK(std::filesystem::exists(out / "results/bias_floor.csv"));
  // ē is a residual norm of mm-scale TOF and touch noise on this rig.
  CHECK(j["ebar_ours_mm"].get<double>() > 0.05);
  CHECK(j["ebar_ours_mm"].get<double>() < 20.0);
  CHECK(j["ebar_paper_pipeline_mm"].get<double>() > 0.05);
  if (j["peach_median_error_mm"].is_number())
    CHECK(j["peach_median_error_mm"].get<double>() < 60.0);
  CHECK(std::filesystem::exists(out / "results.md"));
  CHECK(std::filesystem::exists(out / "results/table1.csv"));
  CHECK(std::filesystem::exists(out / "results/fig7_ebar.svg"));
  std::filesystem::remove_all(out);
}

TEST_CASE("handeye bench rejects bad arguments with exit code 2") {
  const std::filesystem::path exe = std::filesystem::path(HANDEYE_BINARY_DIR) / "server/handeye";
  if (!std::filesystem::exists(exe)) HANDEYE_SKIP("the handeye executable is not built");
  int status = -1;
  run_command(exe.string() + " bench --trials 1 2>/dev/null", status);
  CHECK(status == 2);
  run_command(exe.string() + " bench --bogus 2>/dev/null", status);
  CHECK(status == 2);
}
