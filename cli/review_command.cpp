// SPDX-License-Identifier: GPL-3.0-or-later
#include <cctype>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json_field.h"
#include "core/staging_folder.h"
#include "review_ratings.h"

namespace hullmap::cli {
namespace {

namespace fs = std::filesystem;

struct ReviewOptions {
  std::string dive, model, coverage, output, ratings;
};

// The page's own files (cli/review/) and three.js with its glTF loader and
// orbit controls (npm, installed by scripts/install-dependencies.sh).
const fs::path kPageFolder = HULLMAP_REVIEW_PAGE_DIR;
const fs::path kThreeFolder = HULLMAP_THREE_DIR;

std::string base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string text;
  text.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t left = std::min<size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (size_t k = 0; k < 3; ++k) group = group << 8 | (k < left ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (size_t k = 0; k < 4; ++k) text += k <= left ? kDigits[(group >> (18 - 6 * k)) & 63] : '=';
  }
  return text;
}

// A file's file:// address, with the characters a URL may not hold
// (spaces, '#', '%', non-ASCII bytes, ...) percent-encoded (RFC 3986).
std::string fileAddress(const fs::path& path) {
  std::string address = "file://";
  for (const unsigned char c : fs::absolute(path).lexically_normal().string()) {
    if (std::isalnum(c) || std::strchr("/-._~", c)) {
      address += static_cast<char>(c);
    } else {
      char escaped[4];
      std::snprintf(escaped, sizeof escaped, "%%%02X", c);
      address += escaped;
    }
  }
  return address;
}

// A file the page needs, copied into the staging folder; InputError naming
// it where it is missing.
void copyInto(const fs::path& source, const fs::path& folder, const std::string& remedy) {
  if (!fs::is_regular_file(source)) throw InputError(source.string() + ": missing (" + remedy + ")");
  fs::copy_file(source, folder / source.filename());
}

nlohmann::json writeReviewPage(const ReviewOptions& options) {
  StagingFolder staging(options.output);  // all or nothing; an unwritable place is found first
  const fs::path coverage_json = fs::path(options.coverage) / "coverage.json";
  if (!fs::is_regular_file(coverage_json)) {
    throw InputError(coverage_json.string() + ": missing (--coverage is the folder hullmap coverage wrote)");
  }
  const nlohmann::json coverage = parseJsonStrictly(readFile(coverage_json.string()), coverage_json.string());
  if (coverage.value("format", "") != "hullmap-coverage/1") {
    throw InputError(coverage_json.string() + ": not a hullmap coverage report (format hullmap-coverage/1)");
  }
  if (!fs::is_regular_file(options.model)) throw InputError(options.model + ": missing (--model is hullmap texture's .glb)");
  const std::string model = readFile(options.model);
  if (model.size() < 12 || model.compare(0, 4, "glTF") != 0) throw InputError(options.model + ": not a glTF binary (.glb)");
  std::map<int, std::string> region_names;
  for (const nlohmann::json& region : coverage.at("regions")) {
    region_names[region.at("region").get<int>()] = region.at("name").get<std::string>();
  }
  std::optional<std::vector<RegionRating>> ratings;
  if (!options.ratings.empty()) ratings = readRatings(options.ratings, region_names);

  const fs::path& out = staging.path();
  const std::string reinstall = "run scripts/install-dependencies.sh";
  for (const char* file : {"index.html", "review.js", "review.css"}) copyInto(kPageFolder / file, out, "the source tree's cli/review");
  for (const char* file : {"build/three.min.js", "examples/js/loaders/GLTFLoader.js", "examples/js/controls/OrbitControls.js"}) {
    copyInto(kThreeFolder / file, out, reinstall);
  }
  for (const char* picture : {"coverage_map.png", "gsd_histogram.png", "coverage_over_time.png"}) {
    copyInto(fs::path(options.coverage) / picture, out, "hullmap coverage writes it");
  }
  fs::copy_file(options.model, out / "model.glb");
  const nlohmann::json page_data = {{"dive", fs::path(options.dive).filename().string()},
                                    {"model_name", fs::path(options.model).filename().string()},
                                    {"model_id", fs::absolute(options.model).string()},
                                    {"coverage", coverage},
                                    {"ratings", ratings ? ratingsJson(*ratings) : nlohmann::json()}};
  writeFileAtomically((out / "data.js").string(), "window.hullmapReview = " + page_data.dump() + ";\n");
  writeFileAtomically((out / "model.js").string(), "window.hullmapModelBase64 = \"" + base64(model) + "\";\n");
  nlohmann::json report = {{"address", fileAddress(fs::path(options.output) / "index.html")},
                           {"regions", region_names.size()},
                           {"model_bytes", model.size()}};
  if (ratings) {
    report["ratings"] = options.ratings;
    report["summary"] = summariseRatings(*ratings, coverage.at("regions"));
    writeFileAtomically((out / "ratings_summary.json").string(), report["summary"].dump(2) + "\n");
  }
  staging.commit();
  return report;
}

}  // namespace

void addReviewCommand(CLI::App& app) {
  auto o = std::make_shared<ReviewOptions>();
  CLI::App* review = app.add_subcommand(
      "review",
      "writes a dive's review page: one HTML file, opened from disk with no network, with the textured model in a "
      "3D viewer (three.js, copied beside it), the coverage report's figures, map and plots, and a table of the "
      "hull's regions (niche areas apart) in which the reviewer rates each (Level of Fouling 0-5, IMO 0-4) with a "
      "note, clicking the model to pick the region there. The page keeps the ratings in the browser and downloads "
      "them as ratings.json; given back with --ratings, they appear in the page again and are summarised per "
      "region and for the whole vessel (the worst region's rating, and the rated area at each rating), printed "
      "and written to OUT/ratings_summary.json. Prints the page's file:// address.\n\n"
      "Example:\n  hullmap review demo-dive --model demo-dive/texture/model.glb --coverage demo-dive/coverage "
      "--out demo-dive/review");
  review->add_option("dive", o->dive, "the dive folder")->required()->check(CLI::ExistingDirectory);
  review->add_option("--model", o->model, "the textured model (hullmap texture's .glb)")->required();
  review->add_option("--coverage", o->coverage, "the folder hullmap coverage wrote")->required();
  review->add_option("--out", o->output, "the folder to write the page into (must not exist)")->required();
  review->add_option("--ratings", o->ratings, "ratings.json as the page downloads it, to show and summarise");
  review->callback([o] { std::printf("%s\n", writeReviewPage(*o).dump(2).c_str()); });
}

}  // namespace hullmap::cli
