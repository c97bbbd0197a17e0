// SPDX-License-Identifier: GPL-3.0-or-later
#include <sys/stat.h>

#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.h"
#include "core/error.h"
#include "number_checks.h"
#include "rig/opencv_calibration.h"
#include "rig/rig_file.h"

namespace hullmap::cli {
namespace {

struct ImportOptions {
  std::string opencv_path;
  std::string output_path;
  std::string template_rig = "default";
  std::string distortion = "opencv";
  double metres_per_unit = 1.0;
  std::vector<int> image_size;
  bool force = false;
};

void runCheck(const std::string& spec) {
  const StereoRig rig = loadRigAndWarn(spec).rig;
  std::printf("%s: valid hullmap-rig/1, baseline %.2f mm, left %d x %d px, right %d x %d px\n",
              spec.c_str(), rig.baselineM() * 1000, rig.left.imageSize().width,
              rig.left.imageSize().height, rig.right.imageSize().width,
              rig.right.imageSize().height);
}

void runImport(const ImportOptions& options) {
  // Checked first so that a mistake costs no work; the write itself also
  // refuses to replace, so nothing created meanwhile is lost either.
  struct stat existing;
  if (!options.force && stat(options.output_path.c_str(), &existing) == 0) {
    throw InputError(options.output_path + ": already exists (use --force to replace it)");
  }
  OpenCvImportOptions import;
  import.distortion_model =
      options.distortion == "fisheye" ? DistortionModel::kFisheye : DistortionModel::kOpenCv;
  import.metres_per_unit = options.metres_per_unit;
  if (options.image_size.size() == 2) import.image_size = ImageSize{options.image_size[0], options.image_size[1]};
  const LoadedRig template_rig = loadRigAndWarn(options.template_rig);
  const StereoRig rig = importOpenCvStereo(options.opencv_path, template_rig.rig, import);
  writeRigFile(rig, options.output_path, template_rig.optics,
               options.force ? ExistingFile::kReplace : ExistingFile::kKeep);
  std::printf("%s: written from %s (ports and media from rig %s), baseline %.2f mm\n",
              options.output_path.c_str(), options.opencv_path.c_str(),
              options.template_rig.c_str(), rig.baselineM() * 1000);
}

}  // namespace

void addRigCommands(CLI::App& app) {
  CLI::App* rig = app.add_subcommand("rig", "rig files: check and import");
  rig->require_subcommand(1);

  auto spec = std::make_shared<std::string>("default");
  CLI::App* check = rig->add_subcommand(
      "check", "validate a rig file and summarise it; errors name the field.\n\n"
               "Example:\n  hullmap rig check --rig my-rig.json");
  check->add_option("--rig", *spec, "rig file (JSON) or 'default'")->required();
  check->callback([spec] { runCheck(*spec); });

  auto options = std::make_shared<ImportOptions>();
  CLI::App* import = rig->add_subcommand(
      "import",
      "turn an OpenCV stereo calibration (FileStorage YAML/XML with M1 D1 M2 D2 R T) into a "
      "rig file; the ports and media come from a template rig.\n\n"
      "Example:\n  hullmap rig import --opencv stereo.yml --image-size 1024 768 "
      "--metres-per-unit 0.001 --out my-rig.json");
  import->add_option("--opencv", options->opencv_path, "OpenCV calibration file")
      ->required()
      ->check(CLI::ExistingFile);
  import->add_option("--out", options->output_path, "rig file to write")->required();
  import->add_option("--template", options->template_rig,
                     "rig whose ports and media the new rig takes")
      ->capture_default_str();
  import->add_option("--distortion", options->distortion, "meaning of D1 and D2")
      ->check(CLI::IsMember({"opencv", "fisheye"}))
      ->capture_default_str();
  import->add_option("--metres-per-unit", options->metres_per_unit,
                     "unit of T (0.001 when the target was measured in mm)")
      ->check(finitePositive(1))
      ->capture_default_str();
  import->add_option("--image-size", options->image_size,
                     "width and height in pixels, when the file has no image_width/image_height")
      ->expected(2);
  import->add_flag("--force", options->force, "replace --out if it exists");
  import->callback([options] { runImport(*options); });
}

}  // namespace hullmap::cli
