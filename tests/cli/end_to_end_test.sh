#!/usr/bin/env bash
# The hullmap program end to end: outputs, exit codes and error messages.
# HULLMAP is the program under test.
set -u
hullmap=${HULLMAP:?set HULLMAP to the hullmap executable}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

check() {  # check NAME CONDITION...
  local name=$1; shift
  if "$@"; then passes=$((passes + 1)); else echo "FAIL: $name"; failures=$((failures + 1)); fi
}

# run EXPECTED_CODE ARGS... ; leaves stdout in $work/out and stderr in $work/err
run() {
  local expected=$1; shift
  "$hullmap" "$@" >"$work/out" 2>"$work/err" <"${stdin:-/dev/null}"
  local code=$?
  if [ "$code" -ne "$expected" ]; then
    echo "FAIL: hullmap $* exited $code, expected $expected"; cat "$work/err"
    failures=$((failures + 1))
  else
    passes=$((passes + 1))
  fi
}

# Help on every command, with an example.
for command in "" "camera" "camera project" "camera backproject" "camera report" "rig" "rig check" "rig import" "bench" "bench projection" "bench render" \
               "optics" "optics water" "optics air" "optics material" "optics chromatic" "optics sensitivity" "optics wavelengths" "optics ctd" \
               "dive" "dive init" "dive check" "simulate" "calibrate" "calibrate air" "calibrate port" \
               "stereo" "stereo pair" "eval depth" "bench stereo" "fuse" "points" "mesh" "eval mesh" "bench mesh" "restore" "gltf" "texture" "eval texture" "eval poses" "slam" "bench slam" "coverage" "eval coverage" "review"; do
  # shellcheck disable=SC2086
  run 0 $command --help
  check "help of '$command' has an example" grep -q "Example" "$work/out"
done
run 2
run 2 no-such-command

# Project and back-project: a round trip through the default rig.
printf '0.1 0.05 0.8\n\n# a comment\n-0.3 0.2 1.5\n0 0 -1\n' >"$work/points"
stdin="$work/points" run 0 camera project --rig default --camera left
check "project prints one line per point" test "$(wc -l <"$work/out")" -eq 3
check "behind the camera is invalid" test "$(sed -n 3p "$work/out")" = "invalid"
check "pixels have 9 decimals" grep -Eq '^[0-9]+\.[0-9]{9} [0-9]+\.[0-9]{9}$' <(head -1 "$work/out")
head -2 "$work/out" | paste -d' ' - <(printf '0.8\n1.5\n') >"$work/pixels"
stdin="$work/pixels" run 0 camera backproject --rig default --camera left
check "back projection returns the points" awk 'NR==1 && (($1-0.1)^2 + ($2-0.05)^2 > 1e-16) {exit 1} NR==2 && (($1+0.3)^2 + ($2-0.2)^2 > 1e-16) {exit 1}' "$work/out"

printf '600 400 1e100\n600 400 0.5\n' >"$work/far"
stdin="$work/far" run 0 camera backproject --rig default
check "huge numbers keep one line each" test "$(wc -l <"$work/out")" -eq 2

printf '0.1 0.05\n' >"$work/bad"
stdin="$work/bad" run 2 camera project --rig default
check "a malformed line is named" grep -q "line 1" "$work/err"
check "nothing is printed for bad input" test ! -s "$work/out"
printf '0.1 nan 0.5\n' >"$work/nan"
stdin="$work/nan" run 2 camera project --rig default
run 2 camera project --rig "$work/missing.json"
check "a missing rig file is named" grep -q "missing.json" "$work/err"
run 2 camera project --rig default --camera middle
run 2 camera project --rig default --channel infrared

# Rig files: a broken field is named; a good one passes.
mkdir "$work/maps"
"$hullmap" camera report --rig default --json "$work/report.json" --heat-maps "$work/maps" >/dev/null
check "report JSON is written" grep -q '"field_of_view_in_water"' "$work/report.json"
check "heat maps are PNG" bash -c "file '$work/maps/left_pixel_shift_fitted_pinhole_0.30m.png' | grep -q PNG || head -c 4 '$work/maps/left_pixel_shift_fitted_pinhole_0.30m.png' | grep -q PNG"
check "one heat map per camera, pinhole and distance" test "$(ls "$work/maps" | wc -l)" -eq 16
run 2 camera report --rig default --heat-maps "$work/no-such-folder"
run 0 camera report --rig default
check "report shows the fields of view" grep -q "in water" "$work/out"
cat >"$work/rig.json" <<'JSON'
{"format": "hullmap-rig/1",
 "media": {"air": 1.0, "port": 1.49, "water": 1.333},
 "cameras": {
  "left":  {"image_size": [1024, 768], "intrinsics": {"fx": 432.05, "fy": 432.05, "cx": 512.85, "cy": 404.85},
            "distortion": {"model": "none"},
            "port": {"normal": [0, 0, 1], "distance_m": 0.005, "thickness_m": 0.012, "diameter_m": 0.19},
            "rig_from_camera": {"rotation_wxyz": [1, 0, 0, 0], "translation_m": [0, 0, 0]}},
  "right": {"image_size": [1024, 768], "intrinsics": {"fx": 432.05, "fy": 432.05, "cx": 512.85, "cy": 404.85},
            "distortion": {"model": "none"},
            "port": {"normal": [0, 0, 1], "distance_m": 0.005, "thickness_m": -0.012, "diameter_m": 0.19},
            "rig_from_camera": {"rotation_wxyz": [1, 0, 0, 0], "translation_m": [0.1207, 0, 0]}}}}
JSON
run 2 rig check --rig "$work/rig.json"
check "the wrong field is named" grep -q "cameras.right.port.thickness_m: must be positive" "$work/err"
sed -i 's/-0.012/0.012/' "$work/rig.json"
run 0 rig check --rig "$work/rig.json"

# Import from OpenCV: refuses to overwrite, writes a readable rig.
cat >"$work/stereo.yml" <<'YAML'
%YAML:1.0
---
image_width: 1024
image_height: 768
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 430., 0., 512., 0., 430., 384., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.02, 0., 0., 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 431., 0., 510., 0., 431., 386., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.02, 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -120.7, 0., 0. ]
YAML
run 0 rig import --opencv "$work/stereo.yml" --metres-per-unit 0.001 --out "$work/imported.json"
run 0 rig check --rig "$work/imported.json"
check "imported baseline" grep -q "baseline 120.70 mm" "$work/out"
cp "$work/imported.json" "$work/before.json"
run 2 rig import --opencv "$work/stereo.yml" --metres-per-unit 0.001 --out "$work/imported.json"
check "an existing file is not overwritten" cmp -s "$work/imported.json" "$work/before.json"
run 2 rig import --opencv "$work/stereo.yml" --out "$work/metres.json"
check "an implausible baseline is explained" grep -q "millimetres" "$work/err"
check "no half-written output" test ! -e "$work/metres.json"
run 2 camera report --rig default --json /nonexistent-folder/report.json
check "an unwritable output is named" grep -q "/nonexistent-folder/report.json" "$work/err"

# Optics: indices alone with 9 decimals, bad values exit 2 naming the variable.
run 0 optics water --temperature-c 20 --salinity-psu 0 --pressure-dbar 0 --wavelength-nm 589.3
check "pure water at 20 degC is 1.33299" grep -Eq '^1\.3329[89][0-9]{4}$' "$work/out"
run 0 optics water --temperature-c 20 --salinity-psu 0 --pressure-dbar 0 --wavelength-nm 589.3 --model quan-fry
check "Quan & Fry prints one index" grep -Eq '^1\.33[0-9]{7}$' "$work/out"
run 2 optics water --temperature-c 90 --salinity-psu 35 --pressure-dbar 0 --wavelength-nm 550
check "far out of range names the variable" grep -q "temperature" "$work/err"
run 0 optics water --temperature-c 32 --salinity-psu 35 --pressure-dbar 0 --wavelength-nm 550
check "slightly out of range warns" grep -q "warning" "$work/err"
run 0 optics air --temperature-c 20 --pressure-pa 101325 --relative-humidity 0.5 --co2-ppm 450 --wavelength-nm 633
check "air index" grep -Eq '^1\.0002[0-9]{5}$' "$work/out"
run 2 optics air --temperature-c 20 --pressure-pa 101325 --relative-humidity 1.5 --co2-ppm 450 --wavelength-nm 633
run 0 optics material bk7 --wavelength-nm 587.56
check "BK7 at the d line" grep -Eq '^1\.5168[0-9]{5}$' "$work/out"
run 2 optics material glass --wavelength-nm 587.56
run 0 optics chromatic --rig default --distance-m 0.5 --heat-map "$work/ca.png"
check "chromatic heat map written" test -s "$work/ca.png"
run 2 optics chromatic --rig default --distance-m 0.5 --heat-map "$work/ca.png"
check "an existing heat map is kept" grep -q "already exists" "$work/err"
run 0 optics sensitivity --rig default --assumed salinity_psu=0 --true salinity_psu=35 --distance-m 0.5 --heat-maps "$work/maps"
check "sensitivity table" grep -q "triangulation (mm)" "$work/out"
check "sensitivity heat maps" test -s "$work/maps/sensitivity_triangulation_mm.png"
run 2 optics sensitivity --rig "$work/rig.json" --assumed salinity_psu=0 --true salinity_psu=35
check "media-only rigs cannot be varied" grep -q "nothing to vary" "$work/err"
printf 'time_s,temperature_c,salinity_psu,depth_m\n0,18,34,1\n60,16,35,11\n' >"$work/ctd.csv"
run 0 optics ctd --rig default --log "$work/ctd.csv" --time 0 --time 30 --time 60
check "one line a time" test "$(wc -l <"$work/out")" -eq 4
run 2 optics ctd --rig default --log "$work/ctd.csv" --time 61
check "no extrapolation" grep -q "outside the log" "$work/err"
printf 'wavelength_nm,red,green,blue\n400,0,0,0.2\n450,0,0.1,1\n500,0,0.6,0.5\n550,0.1,1,0.1\n600,1,0.4,0\n650,0.6,0,0\n700,0,0,0\n' >"$work/sensor.csv"
run 0 optics wavelengths --response "$work/sensor.csv"
check "three wavelengths" test "$(wc -l <"$work/out")" -eq 3

# Dive folders: built from two image folders, checked, damage named.
mkdir -p "$work/cam0" "$work/cam1"
for i in 0 1; do
  cp "$work/ca.png" "$work/cam0/frame$i.png"
  cp "$work/ca.png" "$work/cam1/frame$i.png"
done
run 0 dive init --left "$work/cam0" --right "$work/cam1" --fps 10 --out "$work/dive"
check "dive.json written" grep -q '"hullmap-dive/1"' "$work/dive/dive.json"
run 2 dive check "$work/dive"
check "a heat map is not a camera image: the size is named" grep -q "the rig's camera 1024x768" "$work/out"
run 2 dive init --left "$work/cam0" --right "$work/cam1" --fps 10 --out "$work/dive"
check "an existing dive is not overwritten" grep -q "already exists" "$work/err"
run 2 dive check "$work/no-dive"

# The simulator writes a dive that passes its check.
run 0 simulate --preset tiny --frames 1 --out "$work/sim"
run 0 dive check "$work/sim"
check "ground-truth poses" test -s "$work/sim/ground_truth/poses.tum"
run 2 simulate --preset tiny --frames 1 --out "$work/sim"
run 2 simulate --preset enormous --out "$work/sim2"
check "ground-truth mesh" test -s "$work/sim/ground_truth/hull_mesh.ply"
run 0 simulate --preset tiny --frames 1 --fouling none --out "$work/sim-clean"
check "a clean hull says so" grep -q '"fouling": "none"' "$work/sim-clean/ground_truth/hull.json"
run 2 simulate --preset tiny --water 4C --out "$work/sim3"
check "an unknown water type is named" grep -q "4C" "$work/err"
run 2 simulate --preset tiny --encoding bayer_xyzw --out "$work/sim3"
check "an unknown encoding is named" grep -q "bayer_xyzw" "$work/err"
run 2 simulate --preset tiny --bit-depth 12 --out "$work/sim3"
run 2 simulate --preset tiny --fouling heavy --out "$work/sim3"
check "nothing is left of refused simulations" test ! -e "$work/sim3"

sample_left_small=/usr/share/doc/opencv-doc/examples/data/left01.jpg
# Dense stereo on the simulated frame: outputs, and refusals that name the problem.
run 0 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/depth.tiff" --ply "$work/cloud.ply"
check "the depth map, its confidence, preview and point cloud" \
  test -s "$work/depth.tiff" -a -s "$work/depth_confidence.tiff" -a -s "$work/depth.png" -a -s "$work/cloud.ply"
check "the point cloud is a binary PLY" grep -aq "format binary_little_endian 1.0" "$work/cloud.ply"
cp "$work/depth.tiff" "$work/depth-before.tiff"
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/depth.tiff"
check "an existing depth map is not overwritten" cmp -s "$work/depth.tiff" "$work/depth-before.tiff"
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/depth3.png"
check "a depth map must be a TIFF" grep -q "must name a .tiff file" "$work/err"
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/depth3.tiff" --ply "$work/depth3.png"
check "a point cloud over the preview is refused" test ! -e "$work/depth3.tiff" -a ! -e "$work/depth3.png"
head -c 3000 "$work/sim/right/000000.png" >"$work/truncated.png"
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/truncated.png" \
  --out "$work/depth2.tiff"
check "an unreadable image is named" grep -q "truncated.png" "$work/err"
check "nothing is written for a refused pair" test ! -e "$work/depth2.tiff"
run 2 stereo pair --rig default --left "$sample_left_small" --right "$work/sim/right/000000.png" --out "$work/depth2.tiff"
check "an image of the wrong size is named" grep -q "is 640 x 480 px, the rig's cameras 1024 x 768 px" "$work/err"
# The rig with its right camera's block cut out (and the comma before it).
awk 'skip { if ($0 ~ /^    }/) skip = 0; next } /^    "right": \{/ { sub(/,$/, "", prev); skip = 1; next }
     { if (NR > 1) print prev; prev = $0 } END { print prev }' "$work/sim/rig.json" >"$work/no-right-rig.json"
run 2 stereo pair --rig "$work/no-right-rig.json" --left "$work/sim/left/000000.png" \
  --right "$work/sim/right/000000.png" --out "$work/depth2.tiff"
check "a rig without a right camera is named" grep -q "cameras.right: missing" "$work/err"

# The whole dive's depth maps, resumable, and their evaluation against the truth.
run 0 stereo "$work/sim" --out "$work/sim-depth"
check "a depth map and confidence per frame" test -s "$work/sim-depth/left_000000.tiff" -a -s "$work/sim-depth/left_000000_confidence.tiff"
run 0 stereo "$work/sim" --out "$work/sim-depth"
check "frames done are skipped" grep -q "0 of 1 frames to do (1 done before)" "$work/err"
run 0 eval depth --gt "$work/sim/ground_truth/depth" --est "$work/sim-depth" --error-map "$work/depth-error.png"
check "the evaluation is JSON with regions" grep -q '"corners"' "$work/out"
check "the error map" test -s "$work/depth-error.png"
run 0 bench stereo --dive "$work/sim" --frames 1
check "the stereo benchmark compares the three" grep -q '"sgbm_on_perspective_rectification"' "$work/out"
run 2 eval depth --gt "$work/sim-depth" --est "$work/sim/ground_truth/depth"
check "an estimate without ground truth is named" grep -q "right_000000.tiff: missing" "$work/err"

# Fusion, meshing and their evaluation on the tiny dive's three frames
# (4 mm voxels keep it quick), and their refusals.
run 0 simulate --preset tiny --out "$work/sim3f"
run 0 stereo "$work/sim3f" --out "$work/sim3f-depth"
poses3=$work/sim3f/ground_truth/poses.tum
run 0 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --voxel-m 0.004 --out "$work/cloud3.ply"
check "the fused cloud is a binary PLY with the fused properties" \
  grep -aq "property float confidence" "$work/cloud3.ply"
check "fusion prints its summary" grep -q '"points_kept"' "$work/out"
# Tiles are fused side by side and written in their order: in 10 cm tiles
# (many of them), one thread and two write the same cloud.
OMP_NUM_THREADS=1 run 0 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --voxel-m 0.004 \
  --tile-m 0.1 --out "$work/cloud3-one-thread.ply"
OMP_NUM_THREADS=2 run 0 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --voxel-m 0.004 \
  --tile-m 0.1 --out "$work/cloud3-two-threads.ply"
check "in more than ten tiles" test "$(grep -c '"seconds_fusing"' "$work/out")" -gt 10
check "fusion writes the same cloud on one thread as on two" \
  cmp -s "$work/cloud3-one-thread.ply" "$work/cloud3-two-threads.ply"
run 2 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --voxel-m 0.004 --out "$work/cloud3.ply"
check "an existing cloud is not overwritten" grep -q "cloud3.ply" "$work/err"
head -3 "$poses3" >"$work/poses-short.tum"
run 2 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$work/poses-short.tum" --out "$work/cloud-x.ply"
check "a frame without a pose is named" grep -q "no pose within 1 ms of 1 of the dive's 3 frames (frames 2)" "$work/err"
sed '3s/ [0-9.-]* / nan /' "$poses3" >"$work/poses-nan.tum"
run 2 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$work/poses-nan.tum" --out "$work/cloud-x.ply"
check "a NaN pose is refused" grep -q "poses-nan.tum: line 3" "$work/err"
cp -r "$work/sim3f-depth" "$work/depth-bad"
printf 'hello' >"$work/depth-bad/left_000001.tiff"
run 2 fuse "$work/sim3f" --depth "$work/depth-bad" --poses "$poses3" --out "$work/cloud-y.ply"
check "a depth map that is no TIFF is named" grep -q "left_000001.tiff: is not a TIFF file" "$work/err"
rm "$work/depth-bad/left_000001.tiff"
run 2 fuse "$work/sim3f" --depth "$work/depth-bad" --poses "$poses3" --out "$work/cloud-y.ply"
check "a missing depth map is named" grep -q "left_000001.tiff" "$work/err"
check "nothing is written for refused fusion" test ! -e "$work/cloud-x.ply" -a ! -e "$work/cloud-y.ply"
run 2 fuse "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --out "$work/no-such-folder/cloud.ply"
check "an unwritable cloud is named" grep -q "no-such-folder" "$work/err"
run 0 mesh "$work/cloud3.ply" --out "$work/mesh3.ply"
check "the mesh is a binary PLY with per-face views" grep -aq "property ushort views" "$work/mesh3.ply"
OMP_NUM_THREADS=1 run 0 mesh "$work/cloud3.ply" --out "$work/mesh3-one-thread-a.ply"
OMP_NUM_THREADS=1 run 0 mesh "$work/cloud3.ply" --out "$work/mesh3-one-thread-b.ply"
check "on one thread the mesh is the same on every run" \
  cmp -s "$work/mesh3-one-thread-a.ply" "$work/mesh3-one-thread-b.ply"
run 0 mesh "$work/cloud3.ply" --out "$work/mesh3-scale-space.ply" --method scale-space --tile-m 0.1
check "scale space meshes the same cloud in 10 cm tiles" grep -q '"method": "scale-space"' "$work/out"
run 2 mesh "$work/cloud3.ply" --out "$work/mesh-x.ply" --method poisson
check "an unknown method is named" grep -q -- "--method" "$work/err"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n' \
  >"$work/empty.ply"
run 2 mesh "$work/empty.ply" --out "$work/mesh-x.ply"
check "an empty cloud is named" grep -q "empty.ply: 0 points" "$work/err"
head -c 2000 "$work/cloud3.ply" >"$work/cut.ply"
run 2 mesh "$work/cut.ply" --out "$work/mesh-x.ply"
check "a truncated cloud is named" grep -q "cut.ply: PLY file shorter than its header says" "$work/err"
check "nothing is written for a refused mesh" test ! -e "$work/mesh-x.ply"
run 0 eval mesh --gt "$work/sim3f/ground_truth/hull_mesh.ply" --est "$work/mesh3.ply" --samples 20000 \
  --seen-by "$work/sim3f/ground_truth/depth" --poses "$poses3" --rig "$work/sim3f/rig.json" --error-map "$work/mesh-error.png"
check "the mesh evaluation has the Tanks and Temples figures" grep -q '"f_score_2mm"' "$work/out"
check "and the uncropped ones" grep -q '"uncropped"' "$work/out"
check "the mesh error map" test -s "$work/mesh-error.png"
run 0 eval mesh --gt "$work/sim3f/ground_truth/hull_mesh.ply" --est "$work/cloud3.ply" --samples 20000
check "a cloud is evaluated too" grep -q '"precision_1mm"' "$work/out"
# The pose evaluation: the truth against itself moved 1 m is perfect once
# aligned; poses of another clock and a plot that exists are refused.
awk '/^#/ {next} {$2 += 1; print}' "$poses3" >"$work/poses-moved.tum"
run 0 eval poses --gt "$poses3" --est "$work/poses-moved.tum" --plot "$work/poses.png"
check "the pose evaluation has the TUM figures" grep -q '"ate_percent_of_path"' "$work/out"
check "a moved copy of the truth has no error once aligned" \
  awk '/"ate_rmse_m"/ { gsub(/,/, "", $2); found = 1; if ($2 > 1e-6) exit 1 } END { exit !found }' "$work/out"
check "the pose plot" test -s "$work/poses.png"
run 0 eval poses --gt "$poses3" --est "$work/poses-moved.tum" --aligned "$work/poses-aligned.tum"
check "the moved copy, aligned, is the truth again" \
  awk 'FNR == 1 { file++ } /^#/ { next } file == 1 { x[++n] = $2; y[n] = $3; z[n] = $4; next }
       { m++; if ((x[m] - $2)^2 + (y[m] - $3)^2 + (z[m] - $4)^2 > 1e-12) bad = 1 }
       END { exit bad || m != n || n == 0 }' "$poses3" "$work/poses-aligned.tum"
run 2 eval poses --gt "$poses3" --est "$work/poses-moved.tum" --plot "$work/poses.png"
check "an existing plot is not overwritten" grep -q "poses.png" "$work/err"
awk '/^#/ {next} {$1 += 100; print}' "$poses3" >"$work/poses-late.tum"
run 2 eval poses --gt "$poses3" --est "$work/poses-late.tum"
check "poses of another clock are named" grep -q "share a clock" "$work/err"
# The dive's own poses: every frame has one and a status, and the
# trajectory is measured against the truth.
run 0 slam "$work/sim3f" --out "$work/slam3"
check "slam writes its summary" grep -q '"tracking_frames_per_second"' "$work/slam3/summary.json"
check "slam gives every frame a pose" test "$(grep -vc '^#' "$work/slam3/poses.tum")" -eq "$(grep -c '"timestamp_s"' "$work/sim3f/dive.json")"
check "slam gives every frame a status" test "$(($(wc -l <"$work/slam3/frames.csv") - 1))" -eq "$(grep -vc '^#' "$work/slam3/poses.tum")"
check "slam writes its sparse map" grep -aq "element vertex" "$work/slam3/map.ply"
run 0 eval poses --gt "$poses3" --est "$work/slam3/poses.tum"
check "the tiny dive's poses lie within 1 % of its path" \
  awk '/"ate_percent_of_path"/ { gsub(/,/, "", $2); found = 1; if ($2 > 1) exit 1 } END { exit !found }' "$work/out"
run 0 slam "$work/sim3f" --out "$work/slam3p" --model perspective --perspective-fit-m 0.6
check "slam says which camera model it ran on" grep -q '"model": "perspective"' "$work/slam3p/summary.json"
run 0 bench slam --dive "$work/sim3f" --frames 3 --repetitions 1 --json "$work/bench-slam.json"
check "bench slam reports the tracking speed" grep -q '"tracking_frames_per_second_median"' "$work/bench-slam.json"
check "bench slam reports the image size" grep -Eq '"image_width": [1-9]' "$work/bench-slam.json"
check "slam closes loops by default" grep -q '"enabled": true' "$work/slam3/summary.json"
check "slam adjusts the whole dive by default" grep -q '"global_bundle_adjustment"' "$work/slam3/summary.json"
run 0 slam "$work/sim3f" --out "$work/slam3l" --global-adjustment false
check "--global-adjustment false leaves the global bundle adjustment out" \
  test "$(grep -c '"global_bundle_adjustment"' "$work/slam3l/summary.json")" -eq 0
run 0 slam "$work/sim3f" --out "$work/slam3o" --loop-closure false
check "--loop-closure false leaves the loop closure out" grep -q '"enabled": false' "$work/slam3o/summary.json"
check "--loop-closure false leaves the global bundle adjustment out" \
  test "$(grep -c '"global_bundle_adjustment"' "$work/slam3o/summary.json")" -eq 0
run 0 slam "$work/sim3f" --out "$work/slam3e" --backend ekf
check "slam says which back end it ran" grep -q '"backend": "ekf"' "$work/slam3e/summary.json"
check "the EKF gives every frame a pose" test "$(grep -vc '^#' "$work/slam3e/poses.tum")" -eq "$(grep -c '"timestamp_s"' "$work/sim3f/dive.json")"
run 0 eval poses --gt "$poses3" --est "$work/slam3e/poses.tum"
check "the EKF's poses of the tiny dive lie within 1 % of its path" \
  awk '/"ate_percent_of_path"/ { gsub(/,/, "", $2); found = 1; if ($2 > 1) exit 1 } END { exit !found }' "$work/out"
run 2 slam "$work/sim3f" --out "$work/slam-x" --backend ekf --loop-closure true
check "loop closure on the EKF is refused by name" grep -q "loop-closure" "$work/err"
run 2 slam "$work/sim3f" --out "$work/slam-x" --model pinhole
check "an unknown camera model is named" grep -q "pinhole" "$work/err"
run 2 slam "$work/sim3f" --out "$work/slam3"
check "an existing slam folder is not overwritten" grep -q "slam3" "$work/err"
run 2 slam "$work/no-such-dive" --out "$work/slam-x"
check "a missing dive is named" grep -q "no-such-dive" "$work/err"
check "nothing is written for a refused slam" test ! -e "$work/slam-x"
# A dive whose last right image is cut short: named, exit 2, nothing written.
cp -r "$work/sim3f" "$work/sim3cut"
last_right=$(ls "$work/sim3cut/right/" | tail -1)
head -c 3000 "$work/sim3f/right/$last_right" >"$work/sim3cut/right/$last_right"
run 2 slam "$work/sim3cut" --out "$work/slam-cut"
check "slam names an unreadable image" grep -q "right/$last_right" "$work/err"
check "nothing is written for a dive with an unreadable image" test ! -e "$work/slam-cut"
# The unfused depth points lie on the true hull: nine in ten within 5 mm
# (a pinhole back projection would put the image's edges centimetres off).
run 0 points "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --out "$work/points3.ply" --stride 4
check "points prints its summary" grep -q '"points"' "$work/out"
run 0 eval mesh --gt "$work/sim3f/ground_truth/hull_mesh.ply" --est "$work/points3.ply" --samples 20000
check "the depth points lie on the hull" awk '/"precision_5mm"/ { gsub(/,/, "", $2); found = 1; if ($2 < 0.9) exit 1 } END { exit !found }' "$work/out"
run 2 points "$work/sim3f" --depth "$work/sim3f-depth" --poses "$work/poses-short.tum" --out "$work/points-x.ply"
check "points names a frame without a pose" grep -q "no pose within 1 ms" "$work/err"
check "nothing is written for refused points" test ! -e "$work/points-x.ply"
# The mesh as glTF, passed by the Khronos validator, and its refusals.
validates() {  # validates GLB: the Khronos validator finds no error and no warning (its report in $work/validator.json)
  node "$(dirname "$0")/../../scripts/gltf-validator/validate.mjs" "$1" >"$work/validator.json"
}
run 0 gltf "$work/mesh3.ply" --out "$work/model3.glb" --dive "$work/sim3f"
check "the model passes the glTF validator with nothing to report" validates "$work/model3.glb"
check "the model names its dive" grep -aq '"first_timestamp_s"' "$work/model3.glb"
run 2 gltf "$work/mesh3.ply" --out "$work/model3.glb"
check "an existing model is not overwritten" grep -q "model3.glb" "$work/err"
run 2 gltf "$work/cloud3.ply" --out "$work/model-x.glb"
check "a cloud without faces is refused" grep -q "cloud3.ply" "$work/err"
check "nothing is written for a refused model" test ! -e "$work/model-x.glb"
# The textured model of the tiny dive, passed by the validator, and its refusals.
run 0 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --out "$work/textured3.glb"
check "texture prints its summary" grep -q '"faces_textured"' "$work/out"
check "the textured model passes the glTF validator with nothing to report" validates "$work/textured3.glb"
check "its pages are images in the binary buffer" grep -q '"image/jpeg"' "$work/validator.json"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --out "$work/textured3.glb"
check "an existing textured model is not overwritten" grep -q "textured3.glb" "$work/err"
run 2 texture "$work/sim3f" --mesh "$work/cloud3.ply" --poses "$poses3" --out "$work/textured-x.glb"
check "texture refuses a mesh without faces" grep -q "cloud3.ply" "$work/err"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$work/poses-short.tum" --out "$work/textured-x.glb"
check "texture names a frame without a pose" grep -q "no pose within 1 ms" "$work/err"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --out "$work/textured-x.glb" --max-texture-px 100
check "a page smaller than an image is refused" grep -q -- "--max-texture-px" "$work/err"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --out "$work/no-such-folder/textured.glb"
check "an unwritable model is named" grep -q "no-such-folder" "$work/err"
check "nothing is written for a refused texture" test ! -e "$work/textured-x.glb"
# A model textured without frame 1, judged by that frame beside the baseline.
run 0 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --exclude-frames 1 --out "$work/held3.glb"
check "the model records the frame kept apart" grep -aq '"excluded_frames":\[1\]' "$work/held3.glb"
check "the view selection lowered its energy" awk '/"energy"/ { gsub(/,/, "", $2); e = $2 } /"energy_largest_views"/ { gsub(/,/, "", $2); l = $2 } END { exit !(e < l) }' "$work/out"
run 0 eval texture --model "$work/held3.glb" --dive "$work/sim3f" --poses "$poses3" --frames 1 --images "$work/eval-images3"
check "eval texture reports seams and the baseline's figures" grep -q '"seam_step"' "$work/out"
check "the rendering resembles the frame it was not textured from" \
  awk '/"psnr_db"/ { gsub(/,/, "", $2); n++; if ($2 < 12) exit 1 } END { exit n != 2 }' "$work/out"
check "eval texture writes each view's comparison" test -s "$work/eval-images3/000001_right.png"
run 0 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --exclude-frames 1 --attenuation compensate \
  --out "$work/held3c.glb"
check "the compensated texture reports its lighting beside the true attenuation" grep -q '"true_attenuation_per_m"' "$work/out"
check "and records it in the model" grep -aq '"reference_distance_m"' "$work/held3c.glb"
check "and says whether the views' distances could tell the attenuation from the flat field" \
  grep -q '"independent_distance_spread_m"' "$work/out"
check "the compensated model passes the glTF validator with nothing to report" validates "$work/held3c.glb"
run 0 eval texture --model "$work/held3c.glb" --dive "$work/sim3f" --poses "$poses3" --frames 1
check "a compensated model is relit for the frame it is judged by" grep -q '"relit": true' "$work/out"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --attenuation brighten --out "$work/textured-x.glb"
check "an unknown --attenuation is refused" grep -q -- "--attenuation" "$work/err"
run 2 eval texture --model "$work/held3.glb" --dive "$work/sim3f" --poses "$poses3" --frames 0
check "a frame the model was textured from cannot judge it" grep -q "frame 0 was textured from" "$work/err"
run 2 eval texture --model "$work/cloud3.ply" --dive "$work/sim3f" --poses "$poses3" --frames 1
check "a file that is not a model is named" grep -q "cloud3.ply: not a readable glTF binary" "$work/err"
run 2 texture "$work/sim3f" --mesh "$work/mesh3.ply" --poses "$poses3" --exclude-frames all --out "$work/textured-x.glb"
check "excluding every frame is refused" grep -q "leaves no frame to texture from" "$work/err"
check "nothing is written for it" test ! -e "$work/textured-x.glb"
# The coverage of the tiny dive's mesh, judged against what its cameras truly saw, and its refusals.
run 0 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --hull "$work/sim3f/ground_truth/hull.json" \
  --cloud "$work/cloud3.ply" --out "$work/coverage3"
for file in coverage.json coverage_map.png coverage_cells.png gsd_histogram.png coverage_over_time.png; do
  check "coverage writes $file" test -s "$work/coverage3/$file"
done
check "coverage reports the area seen by two views" grep -q '"area_seen_2_views_m2"' "$work/coverage3/coverage.json"
check "coverage places its regions on the hull" grep -q '"part": "side"' "$work/coverage3/coverage.json"
check "on a known hull, coverage measures what the images hold" grep -q '"area_imaged_m2"' "$work/coverage3/coverage.json"
check "coverage sees most of its own dive's mesh" \
  awk '/"fraction_seen"/ { gsub(/,/, "", $2); found = 1; if ($2 < 0.9) exit 1 } END { exit !found }' "$work/out"
run 0 eval coverage "$work/sim3f" --coverage "$work/coverage3/coverage.json" --samples 20000
check "eval coverage compares the area seen within the mesh" grep -q '"within_mesh"' "$work/out"
check "coverage knows each region's whole area on a known hull" grep -q '"region_fraction_seen"' "$work/coverage3/coverage.json"
check "coverage suggests a Level of Fouling per region" grep -q '"suggested_level_of_fouling"' "$work/coverage3/coverage.json"
check "coverage marks a suggestion from a sliver of its region" grep -q '"partly_seen": true' "$work/coverage3/coverage.json"
check "eval coverage compares the suggestions with the simulator's" grep -q '"within_one_rank_fraction"' "$work/out"
check "eval coverage compares those from regions seen at least half apart" grep -q '"regions_seen_at_least_half"' "$work/out"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --cloud "$work/cloud3.ply" \
  --fouling-brighter-than-paint nan --out "$work/coverage-x"
check "coverage refuses a brightness factor that is not a number" grep -q "fouling-brighter-than-paint" "$work/err"
run 0 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/coverage3u"
check "without a hull, coverage unrolls the mesh" grep -q '"surface_frame": "unrolled"' "$work/coverage3u/coverage.json"
awk '/^#/ { print; next } { $2 = $2 + 100; print }' "$poses3" >"$work/poses-elsewhere.tum"
run 2 coverage "$work/sim3f" --poses "$work/poses-elsewhere.tum" --mesh "$work/mesh3.ply" --out "$work/coverage-x"
check "coverage refuses a mesh no view sees" grep -q "are the mesh and the poses from the same dive" "$work/err"
sed 's/"half_beam_m": [0-9.]*/"half_beam_m": 9.0/' "$work/sim3f/ground_truth/hull.json" >"$work/other-hull.json"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --hull "$work/other-hull.json" --out "$work/coverage-x"
check "coverage refuses a hull its mesh does not lie on" grep -q "off the hull that" "$work/err"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/no-such-mesh.ply" --out "$work/coverage-x"
check "coverage names a missing mesh" grep -q "no-such-mesh.ply" "$work/err"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/no-such-folder/coverage"
check "an unwritable coverage folder is named" grep -q "no-such-folder" "$work/err"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/coverage3"
check "an existing coverage folder is not overwritten" test -s "$work/coverage3/coverage.json"
run 2 coverage "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --gsd-mm 0 --out "$work/coverage-x"
check "nothing is written for a refused coverage" test ! -e "$work/coverage-x"
# The review page of the tiny dive, opened in headless Chromium (scripts/review-page/check_page.mjs): the
# model loads with no console error and shows, a click on it picks a region, a rating typed in downloads
# as ratings.json, and read back it is summarised and shown again.
review_check=$(dirname "$0")/../../scripts/review-page/check_page.mjs
run 0 review "$work/sim3f" --model "$work/textured3.glb" --coverage "$work/coverage3" --out "$work/review3"
check "review prints the page's address" grep -q "file://$work/review3/index.html" "$work/out"
for file in index.html review.js three.min.js GLTFLoader.js OrbitControls.js data.js model.js model.glb coverage_map.png; do
  check "the review page has $file beside it" test -s "$work/review3/$file"
done
region=$(/usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["regions"][0]["region"])' \
  "$work/coverage3/coverage.json")
check "the review page opens from disk, shows the model and downloads a rating" \
  node "$review_check" --page "$work/review3/index.html" --screenshot "$work/review3.png" \
  --rate "$region:4:3:tube worms" --downloads "$work/downloads" >"$work/page.json"
check "the page's check reports the time the model took" grep -q '"seconds_to_model"' "$work/page.json"
run 0 review "$work/sim3f" --model "$work/textured3.glb" --coverage "$work/coverage3" --out "$work/review3r" \
  --ratings "$work/downloads/ratings.json"
check "review summarises the ratings for the whole vessel" grep -q '"worst_level_of_fouling": 4' "$work/out"
check "and writes the summary beside the page" test -s "$work/review3r/ratings_summary.json"
check "the page shows the ratings read back" node "$review_check" --page "$work/review3r/index.html" \
  --expect "$region:4:3:tube worms" >"$work/page.json"
sed 's/"level_of_fouling": 4/"level_of_fouling": 7/' "$work/downloads/ratings.json" >"$work/bad-ratings.json"
run 2 review "$work/sim3f" --model "$work/textured3.glb" --coverage "$work/coverage3" --out "$work/review-x" \
  --ratings "$work/bad-ratings.json"
check "review names a rating out of its scale" grep -q "bad-ratings.json: ratings\[[0-9]*\].level_of_fouling" "$work/err"
run 2 review "$work/sim3f" --model "$work/no-such-model.glb" --coverage "$work/coverage3" --out "$work/review-x"
check "review names a missing model" grep -q "no-such-model.glb: missing" "$work/err"
run 2 review "$work/sim3f" --model "$work/mesh3.ply" --coverage "$work/coverage3" --out "$work/review-x"
check "review refuses a model that is not a glTF binary" grep -q "mesh3.ply: not a glTF binary" "$work/err"
run 2 review "$work/sim3f" --model "$work/textured3.glb" --coverage "$work/sim3f" --out "$work/review-x"
check "review names a folder without a coverage report" grep -q "coverage.json: missing" "$work/err"
run 2 review "$work/sim3f" --model "$work/textured3.glb" --coverage "$work/coverage3" --out "$work/no-such-folder/review"
check "an unwritable review folder is named" grep -q "no-such-folder" "$work/err"
check "nothing is written for a refused review" test ! -e "$work/review-x"
# Restoration with the tiny dive's mesh, and its refusals.
run 0 restore "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/restored3" --frames 1-2
check "restore writes both cameras' corrected and pinhole images" \
  test -s "$work/restored3/corrected/left/000001.png" -a -s "$work/restored3/corrected/right/000002.png" \
  -a -s "$work/restored3/pinhole/left/000002.png" -a -s "$work/restored3/pinhole/right/000001.json"
check "and not the frame left out" test ! -e "$work/restored3/corrected/left/000000.png"
check "the pinhole's intrinsics beside its image" grep -q '"fx"' "$work/restored3/pinhole/left/000001.json"
check "the misalignment left against the true depth is under 0.1 px" \
  awk '/"red_after"|"blue_after"/ { after = 1 } after && /"max_px"/ { gsub(/,/, "", $2); found++; if ($2 >= 0.1) exit 1; after = 0 } END { exit found != 2 }' \
  "$work/restored3/restore.json"
run 2 restore "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/restored3"
check "an existing restore folder is not overwritten" grep -q "restored3" "$work/err"
run 2 restore "$work/sim3f" --poses "$poses3" --mesh "$work/cloud3.ply" --out "$work/restored-x"
check "a mesh without faces is named" grep -q "cloud3.ply" "$work/err"
run 2 restore "$work/sim3f" --poses "$work/poses-short.tum" --mesh "$work/mesh3.ply" --out "$work/restored-x"
check "restore names a frame without a pose" grep -q "no pose within 1 ms" "$work/err"
run 2 restore "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/restored-x" --frames 2-5
check "a frame the dive does not have is named" grep -q "frames 0 to 2, not 5" "$work/err"
run 2 restore "$work/sim3f" --poses "$poses3" --mesh "$work/mesh3.ply" --out "$work/no-such-folder/restored"
check "an unwritable restore folder is named" grep -q "no-such-folder" "$work/err"
check "nothing is written for a refused restore" test ! -e "$work/restored-x" -a ! -e "$work/no-such-folder"
# The meshing benchmark beside Open3D, on the tiny dive (a few seconds a method).
run 0 bench mesh --dive "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --out "$work/bench-mesh" \
  --stride 4 --poisson-depth 8
check "bench mesh compares three methods" test "$(grep -c '"method"' "$work/bench-mesh/bench_mesh.json")" -eq 3
check "with their figures" grep -q '"f_score_1mm"' "$work/bench-mesh/bench_mesh.json"
run 2 bench mesh --dive "$work/sim3f" --depth "$work/sim3f-depth" --poses "$poses3" --out "$work/bench-mesh"
check "bench mesh does not write into an existing folder" grep -q "bench-mesh: exists" "$work/err"

# A whole dive's bad input is refused before any frame is computed, naming the problem.
bad_dive() {  # bad_dive NAME SED-EXPRESSION: a copy of the simulated dive with dive.json edited
  rm -rf "$work/$1"; cp -r "$work/sim" "$work/$1"
  sed -i "$2" "$work/$1/dive.json"
}
bad_dive escaping 's|"left/000000.png"|"../sim/left/000000.png"|'
run 2 stereo "$work/escaping" --out "$work/escaping-depth"
check "a path out of the dive is refused" grep -q "escapes the dive folder" "$work/err"
check "nothing is computed for a refused dive" test ! -e "$work/escaping-depth"
bad_dive deep 's|"bit_depth": 8|"bit_depth": 16|'
run 2 stereo "$work/deep" --out "$work/deep-depth"
check "a bit depth other than declared is refused" grep -q "is 8 bit, dive.json says 16" "$work/err"
bad_dive empty '/"frames"/,/\]/c\  "frames": [],'
run 2 stereo "$work/empty" --out "$work/empty-depth"
check "a dive without frames is refused" grep -q "no frames" "$work/err"
# Resume trusts only outputs that read back whole, and replaces nothing.
mkdir -p "$work/fake-depth" "$work/lone-depth"
printf 'hello' >"$work/fake-depth/left_000000.tiff"
cp "$work/sim-depth/left_000000.tiff" "$work/fake-depth/left_000000_confidence.tiff"
run 2 stereo "$work/sim" --out "$work/fake-depth"
check "a text file named like a depth map is not taken for one" grep -q "left_000000.tiff: is not a TIFF file" "$work/err"
check "nor replaced" test "$(cat "$work/fake-depth/left_000000.tiff")" = hello
cp "$work/sim-depth/left_000000_confidence.tiff" "$work/lone-depth/"
run 2 stereo "$work/sim" --out "$work/lone-depth"
check "a confidence map without its depth map is named" grep -q "left_000000_confidence.tiff: exists without" "$work/err"
run 2 stereo "$work/sim" --out /proc/hullmap-depth
check "an --out that cannot be made is found first" grep -q "/proc/hullmap-depth: cannot be made" "$work/err"
# The CTD log gives each frame its own water: two frames 10 K apart need two matchers.
mkdir -p "$work/ctd-dive/left" "$work/ctd-dive/right"
cp "$work/sim/rig.json" "$work/ctd-dive/"
for n in 000000 000001; do
  cp "$work/sim/left/000000.png" "$work/ctd-dive/left/$n.png"
  cp "$work/sim/right/000000.png" "$work/ctd-dive/right/$n.png"
done
printf 'time_s,temperature_c,salinity_psu,depth_m\n0,10,35,2\n1,20,35,2\n' >"$work/ctd-dive/ctd.csv"
cat >"$work/ctd-dive/dive.json" <<'JSON'
{"format": "hullmap-dive/1", "rig": "rig.json", "ctd_log": "ctd.csv", "images": {"encoding": "rgb", "bit_depth": 8},
 "frames": [{"timestamp_s": 0, "left": "left/000000.png", "right": "right/000000.png"},
            {"timestamp_s": 1, "left": "left/000001.png", "right": "right/000001.png"}]}
JSON
run 0 stereo "$work/ctd-dive" --out "$work/ctd-depth"
check "the CTD log's water is applied per frame" grep -q "the water changes over the dive: 2 matchers" "$work/err"
check "both frames are done" test -s "$work/ctd-depth/left_000001.tiff"
# Every output path is checked before any work: nothing is written.
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/p.tiff" --ply "$work/nodir/k.ply"
check "an unwritable --ply is named" grep -q "nodir/k.ply: cannot be written" "$work/err"
check "and nothing is written before" test ! -e "$work/p.tiff" -a ! -e "$work/p_confidence.tiff" -a ! -e "$work/p.png"

# Numbers: NaN, infinity and absurd values are refused with exit 2, naming the option or field.
for value in nan 1e308 1e-6; do
  run 2 optics chromatic --rig default --distance-m "$value" --heat-map "$work/ca-$value.png"
  check "--distance-m $value is named" grep -q -- "--distance-m" "$work/err"
done
run 2 simulate --preset tiny --standoff-m nan --out "$work/sim-nan"
run 2 simulate --preset tiny --standoff-m 0.4 --standoff-wander-m 0.3 --out "$work/sim-wander"
check "a drift beyond half the stand-off is refused" grep -q -- "--standoff-wander-m" "$work/err"
run 2 dive init --left "$work/cam0" --right "$work/cam1" --fps nan --out "$work/dive-nan"
run 2 stereo pair --rig "$work/sim/rig.json" --left "$work/sim/left/000000.png" --right "$work/sim/right/000000.png" \
  --out "$work/u.tiff" --uniqueness nan
check "--uniqueness nan is named" grep -q -- "--uniqueness" "$work/err"
sed 's/"translation_m": \[0.1207, 0, 0\]/"translation_m": [1e308, 0, 0]/' "$work/rig.json" >"$work/far-rig.json"
run 2 rig check --rig "$work/far-rig.json"
check "a translation of 1e308 m is named" grep -q "cameras.right.rig_from_camera.translation_m" "$work/err"
sed 's/"distortion": {"model": "none"}/"distortion": {"model": "opencv", "k1": -5}/' "$work/rig.json" >"$work/fold-rig.json"
run 2 camera report --rig "$work/fold-rig.json"
check "a lens that folds inside the image gives no NaN report" grep -q "fold back inside the image" "$work/err"
run 2 optics chromatic --rig "$work/fold-rig.json" --heat-map "$work/fold.png"
check "nor a NaN chromatic aberration" test ! -e "$work/fold.png"
# The same response in units of 1e308.
printf 'wavelength_nm,red,green,blue\n400,0,0,2e307\n450,0,1e307,1e308\n500,0,6e307,5e307\n550,1e307,1e308,1e307\n600,1e308,4e307,0\n650,6e307,0,0\n700,0,0,0\n' \
  >"$work/huge-sensor.csv"
run 0 optics wavelengths --response "$work/sensor.csv"
cp "$work/out" "$work/wavelengths"
run 0 optics wavelengths --response "$work/huge-sensor.csv"
check "responses near the largest double give the same wavelengths" cmp -s "$work/out" "$work/wavelengths"

# Existing files are not replaced without --force.
printf 'mine' >"$work/mine.json"
run 2 camera report --rig default --json "$work/mine.json"
check "an existing report JSON is kept" test "$(cat "$work/mine.json")" = mine
run 2 camera report --rig default --heat-maps "$work/maps"
check "existing heat maps are named" grep -q "already exists (use --force to replace it)" "$work/err"
run 0 camera report --rig default --heat-maps "$work/maps" --force

# Output that cannot be written exits 1.
if [ -w /dev/full ]; then
  for command in "camera project --rig default" "camera report --rig default" \
                 "optics water --temperature-c 20 --salinity-psu 0 --pressure-dbar 0 --wavelength-nm 589.3"; do
    # shellcheck disable=SC2086
    "$hullmap" $command <"$work/points" >/dev/full 2>"$work/err"
    check "'$command' into a full disk exits 1" test $? -eq 1
    check "'$command' names standard output" grep -q "standard output: cannot be written" "$work/err"
  done
fi

# In-air calibration on OpenCV's sample stereo images (Debian's opencv-doc).
sample=/usr/share/doc/opencv-doc/examples/data
mkdir -p "$work/cal/left" "$work/cal/right"
for n in 01 02 03 04 05 06 07 08 09 11 12 13 14; do
  cp "$sample/left$n.jpg" "$work/cal/left/"
  cp "$sample/right$n.jpg" "$work/cal/right/"
done
head -c 5000 "$sample/left03.jpg" >"$work/cal/left/left15.jpg"  # truncated
cp "$sample/right03.jpg" "$work/cal/right/right15.jpg"
run 0 calibrate air --left "$work/cal/left" --right "$work/cal/right" --board checkerboard:9x6 --square-m 0.025 \
  --out "$work/cal/rig.json"
check "the truncated image is skipped by name" grep -q "left15.jpg: truncated JPEG" "$work/err"
check "the rig carries its calibration" grep -q '"baseline_sigma_m"' "$work/cal/rig.json"
check "the report folder" test -s "$work/cal/rig-report/report.json" -a -s "$work/cal/rig-report/coverage_left.png"
run 0 rig check --rig "$work/cal/rig.json"
cp "$work/cal/rig.json" "$work/cal/rig-before.json"
run 2 calibrate air --left "$work/cal/left" --right "$work/cal/right" --square-m 0.025 --out "$work/cal/rig.json"
check "an existing rig is not overwritten" cmp -s "$work/cal/rig.json" "$work/cal/rig-before.json"
run 2 calibrate air --left "$work/cal/left" --board checkerboard:9 --square-m 0.025 --out "$work/cal/other.json"
check "a malformed board is named" grep -q "checkerboard:9" "$work/err"
run 2 calibrate air --left "$work/cal/left" --board charuco:10x7 --square-m 0.05 --dictionary DICT_4X4_50 \
  --out "$work/cal/other.json"
check "a ChArUco board without its marker size is named" grep -q -- "--marker-m" "$work/err"
run 2 calibrate air --left "$work/cal/left" --board charuco:10x7 --square-m 0.05 --marker-m 0.0375 \
  --dictionary DICT_4X4_49 --out "$work/cal/other.json"
check "an unknown dictionary is named" grep -q "DICT_4X4_49" "$work/err"
# The checkerboard sample holds no ChArUco board: every image is named, then too few is an error.
run 2 calibrate air --left "$work/cal/left" --board charuco:10x7 --square-m 0.05 --marker-m 0.0375 \
  --dictionary DICT_4X4_50 --out "$work/cal/other.json"
check "images without the ChArUco board are named" grep -q "left01.jpg: too little of the 10 x 7 ChArUco board" "$work/err"
check "nothing is written without boards" test ! -e "$work/cal/other.json"
mkdir -p "$work/cal/few"
cp "$sample/left01.jpg" "$sample/left02.jpg" "$work/cal/few/"
run 2 calibrate air --left "$work/cal/few" --square-m 0.025 --out "$work/cal/few.json"
check "too few images is an error" grep -q "at least" "$work/err"
check "nothing is written for a refused calibration" test ! -e "$work/cal/few.json" -a ! -e "$work/cal/few-report"

# Port calibration refuses images of another size than the rig's cameras.
run 2 calibrate port --rig default --left "$work/cal/left" --right "$work/cal/right" --square-m 0.025 \
  --out "$work/cal/port.json"
check "images of the wrong size are named" grep -q "left01.jpg: is 640 x 480 px, the others 1024 x 768 px" "$work/err"
check "no pairs is an error" grep -q "only 0 pairs show the board" "$work/err"
check "nothing is written for a refused port calibration" test ! -e "$work/cal/port.json" -a ! -e "$work/cal/port-report"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
