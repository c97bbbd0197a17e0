#!/usr/bin/env bash
# The main job on the built-in default: set up, build, simulate the demo dive
# (once: about 11 minutes on 2 cores, with progress), check it, and run every
# stage that exists on it (stereo, fusion and meshing, with their evaluations),
# printing where the outputs are.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --target hullmap
dive=demo-dive
if [ ! -d "$dive" ]; then
  ./build/hullmap simulate --preset demo --out "$dive"
fi
./build/hullmap dive check "$dive"
mkdir -p "$dive/report"
# --force: this script's own report of the rig, written anew each run.
./build/hullmap camera report --rig "$dive/rig.json" --json "$dive/report/camera.json" --heat-maps "$dive/report" --force
# Dense stereo: every frame's depth map (resumable: frames done are
# skipped), their errors against the ground truth, and the first frame's
# point cloud with its heat map.
./build/hullmap stereo "$dive" --out "$dive/stereo/depth"
if [ ! -e "$dive/report/depth_errors.json" ]; then
  rm -f "$dive/report/depth_error_map.png"  # left by a run stopped between the two
  ./build/hullmap eval depth --gt "$dive/ground_truth/depth" --est "$dive/stereo/depth" --rig "$dive/rig.json" \
    --error-map "$dive/report/depth_error_map.png" > "$dive/report/depth_errors.json.partial"
  mv "$dive/report/depth_errors.json.partial" "$dive/report/depth_errors.json"
fi
if [ ! -e "$dive/stereo/000000.tiff" ]; then
  ./build/hullmap stereo pair --rig "$dive/rig.json" --left "$dive/left/000000.png" --right "$dive/right/000000.png" \
    --out "$dive/stereo/000000.tiff" --ply "$dive/stereo/000000.ply"
fi
# The dive's own poses from its images (written whole or not at all), and
# how far they lie from the simulator's true ones.
if [ ! -e "$dive/slam" ]; then
  ./build/hullmap slam "$dive" --out "$dive/slam" > /dev/null
fi
# The evaluation also writes SLAM's poses moved by the one rigid motion
# that best aligns them with the truth: the model built with them can then
# be compared with the true hull, while its shape is SLAM's alone (a real
# dive's stays in its first camera's frame).
aligned=$dive/slam/poses_aligned_to_truth.tum
if [ ! -e "$dive/report/pose_errors.json" ] || [ ! -e "$aligned" ]; then
  rm -f "$dive/report/pose_errors.png" "$aligned"  # left by a run stopped between them
  ./build/hullmap eval poses --gt "$dive/ground_truth/poses.tum" --est "$dive/slam/poses.tum" \
    --plot "$dive/report/pose_errors.png" --aligned "$aligned" > "$dive/report/pose_errors.json.partial"
  mv "$dive/report/pose_errors.json.partial" "$dive/report/pose_errors.json"
fi
# Fusion, meshing and texturing with SLAM's poses, each evaluated against
# the true hull (the part of it the simulator's true depth maps saw, from
# the true poses). Each step is done once: its output is written whole or
# not at all.
mkdir -p "$dive/fusion"
poses=$aligned
truth_poses=$dive/ground_truth/poses.tum
if [ ! -e "$dive/fusion/cloud.ply" ]; then
  ./build/hullmap fuse "$dive" --depth "$dive/stereo/depth" --poses "$poses" --out "$dive/fusion/cloud.ply" \
    > "$dive/fusion/summary.json.partial"
  mv "$dive/fusion/summary.json.partial" "$dive/fusion/summary.json"
fi
if [ ! -e "$dive/report/cloud_errors.json" ]; then
  ./build/hullmap eval mesh --gt "$dive/ground_truth/hull_mesh.ply" --est "$dive/fusion/cloud.ply" \
    --seen-by "$dive/ground_truth/depth" --poses "$truth_poses" --rig "$dive/rig.json" > "$dive/report/cloud_errors.json.partial"
  mv "$dive/report/cloud_errors.json.partial" "$dive/report/cloud_errors.json"
fi
mkdir -p "$dive/mesh"
if [ ! -e "$dive/mesh/mesh.ply" ]; then
  ./build/hullmap mesh "$dive/fusion/cloud.ply" --out "$dive/mesh/mesh.ply" > "$dive/mesh/summary.json.partial"
  mv "$dive/mesh/summary.json.partial" "$dive/mesh/summary.json"
fi
if [ ! -e "$dive/report/mesh_errors.json" ]; then
  rm -f "$dive/report/mesh_error_map.png"  # left by a run stopped between the two
  ./build/hullmap eval mesh --gt "$dive/ground_truth/hull_mesh.ply" --est "$dive/mesh/mesh.ply" \
    --seen-by "$dive/ground_truth/depth" --poses "$truth_poses" --rig "$dive/rig.json" \
    --error-map "$dive/report/mesh_error_map.png" > "$dive/report/mesh_errors.json.partial"
  mv "$dive/report/mesh_errors.json.partial" "$dive/report/mesh_errors.json"
fi
# The textured hull model as glTF.
mkdir -p "$dive/texture"
if [ ! -e "$dive/texture/model.glb" ]; then
  ./build/hullmap texture "$dive" --mesh "$dive/mesh/mesh.ply" --poses "$poses" --attenuation compensate \
    --out "$dive/texture/model.glb" > "$dive/texture/summary.json.partial"
  mv "$dive/texture/summary.json.partial" "$dive/texture/summary.json"
fi
# The texture judged by frames kept apart from it, beside the nearest-view baseline.
held_out=5,25,45,65,85,105,125
if [ ! -e "$dive/report/texture_quality.json" ]; then
  rm -f "$dive/texture/held-out.glb" "$dive/texture/held-out.json"  # left by a run stopped between the two
  ./build/hullmap texture "$dive" --mesh "$dive/mesh/mesh.ply" --poses "$poses" --attenuation compensate \
    --exclude-frames "$held_out" --out "$dive/texture/held-out.glb" > "$dive/texture/held-out.json"
  ./build/hullmap eval texture --model "$dive/texture/held-out.glb" --dive "$dive" --poses "$poses" \
    --frames "$held_out" > "$dive/report/texture_quality.json.partial"
  mv "$dive/report/texture_quality.json.partial" "$dive/report/texture_quality.json"
fi
# What the dive saw of the hull, and how well, per region and with its gaps,
# with a suggested Level of Fouling per region (the aligned poses are in the
# simulator's hull frame, so the true hull's description places the
# regions), judged by what its cameras truly saw and the true fouling.
if [ ! -e "$dive/coverage" ]; then
  ./build/hullmap coverage "$dive" --poses "$poses" --mesh "$dive/mesh/mesh.ply" \
    --hull "$dive/ground_truth/hull.json" --cloud "$dive/fusion/cloud.ply" --out "$dive/coverage" > /dev/null
fi
if [ ! -e "$dive/report/coverage_errors.json" ]; then
  ./build/hullmap eval coverage "$dive" --coverage "$dive/coverage/coverage.json" \
    > "$dive/report/coverage_errors.json.partial"
  mv "$dive/report/coverage_errors.json.partial" "$dive/report/coverage_errors.json"
fi
# Two frames restored with the mesh: chromatic aberration removed, and the
# distortion-free view of a virtual pinhole (written whole or not at all).
if [ ! -e "$dive/restored" ]; then
  ./build/hullmap restore "$dive" --poses "$poses" --mesh "$dive/mesh/mesh.ply" --out "$dive/restored" --frames 0,65
fi
# The dive's review page: the textured model, the coverage and the regions
# to rate, opened from disk in a browser (its address is the last line).
if [ ! -e "$dive/review" ]; then
  ./build/hullmap review "$dive" --model "$dive/texture/model.glb" --coverage "$dive/coverage" --out "$dive/review" \
    > /dev/null
fi
echo "outputs: $dive (images, ground_truth/), $dive/report (camera report, depth and cloud errors JSON, heat maps)," \
  "$dive/stereo/depth (every frame's depth and confidence TIFFs)," \
  "$dive/stereo (frame 000000: depth TIFF, confidence, heat map PNG, point cloud PLY)," \
  "$dive/fusion/cloud.ply (the fused cloud), $dive/mesh/mesh.ply (the hull mesh: open it in MeshLab or CloudCompare)," \
  "$dive/report/mesh_errors.json and mesh_error_map.png (the mesh against the true hull)," \
  "$dive/texture/model.glb (the textured hull model: open it in any glTF viewer)," \
  "$dive/report/texture_quality.json (the texture against frames kept apart, beside a baseline)," \
  "$dive/restored (frames 0 and 65 without chromatic aberration, and as a pinhole would see them)," \
  "$dive/slam (the dive's own poses.tum, each frame's status in frames.csv, the sparse map.ply)," \
  "$dive/report/pose_errors.json and pose_errors.png (those poses against the true ones)," \
  "$dive/coverage (coverage.json: what was seen of the hull and how well, per region, with its gaps;" \
  "coverage_map.png, gsd_histogram.png, coverage_over_time.png)," \
  "$dive/report/coverage_errors.json (that coverage against what the cameras truly saw)," \
  "$dive/review (the review page)"
echo "review page: file://$(cd "$dive/review" && pwd)/index.html"
