#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""COLMAP's incremental structure from motion on a dive's left images, as a
user of COLMAP would run it: the offline peer that `hullmap slam` is
compared with (Debian's colmap 3.8, on the CPU). One OPENCV camera (pinhole
with k1 k2 p1 p2) shared by every image, starting at the in-water focal
length (the rig's focal length times the water's index: a flat port
magnifies by about that) and refined by COLMAP's bundle adjustment with its
distortion; SIFT features; sequential matching (each image with the next
--overlap images), then the mapper. The registered images' poses are
written as TUM (world_from_camera of the left camera, at each frame's
timestamp from dive.json). COLMAP is monocular: its unit is arbitrary, so
compare with `hullmap eval poses --with-scale`. Prints a JSON summary.

Example:
  /usr/bin/python3 scripts/peers/colmap_poses.py --dive demo-dive --work colmap-demo --out colmap-demo/poses.tum
  hullmap eval poses --gt demo-dive/ground_truth/poses.tum --est colmap-demo/poses.tum --with-scale
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def run(arguments, log):
    started = time.monotonic()
    with open(log, "a") as out:
        out.write("$ " + " ".join(arguments) + "\n")
        out.flush()
        result = subprocess.run(arguments, stdout=out, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        sys.exit(f"colmap_poses: {' '.join(arguments[:2])} failed (exit {result.returncode}); see {log}")
    return time.monotonic() - started


def quaternion_to_matrix(w, x, y, z):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quaternion(r):
    """(x, y, z, w) of a rotation matrix (Shepperd's method)."""
    trace = np.trace(r)
    if trace > 0:
        s = 2 * np.sqrt(trace + 1)
        return np.array([(r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s, s / 4])
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2 * np.sqrt(1 + r[i, i] - r[j, j] - r[k, k])
    q = np.zeros(4)
    q[i] = s / 4
    q[j] = (r[j, i] + r[i, j]) / s
    q[k] = (r[k, i] + r[i, k]) / s
    q[3] = (r[k, j] - r[j, k]) / s
    return q


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dive", required=True, help="the dive folder")
    parser.add_argument("--work", required=True, help="a new folder for COLMAP's database, model and log")
    parser.add_argument("--out", required=True, help="the TUM trajectory to write (must not exist)")
    parser.add_argument("--water-index", type=float, default=1.34,
                        help="the water's refractive index for the starting focal length (sea water, green)")
    parser.add_argument("--overlap", type=int, default=10, help="sequential matching: each image with the next N")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    if os.path.exists(args.work) or os.path.exists(args.out):
        sys.exit(f"colmap_poses: {args.work if os.path.exists(args.work) else args.out} exists; nothing is overwritten")

    with open(os.path.join(args.dive, "dive.json")) as f:
        dive = json.load(f)
    rig_path = os.path.join(args.dive, dive.get("rig", "rig.json"))
    with open(rig_path) as f:
        left = json.load(f)["cameras"]["left"]
    k = left["intrinsics"]
    focal = 0.5 * (k["fx"] + k["fy"]) * args.water_index
    timestamps = {os.path.basename(frame["left"]): frame["timestamp_s"] for frame in dive["frames"]}
    image_folder = os.path.join(args.dive, os.path.dirname(dive["frames"][0]["left"]))

    os.makedirs(args.work)
    log = os.path.join(args.work, "colmap.log")
    database = os.path.join(args.work, "database.db")
    sparse = os.path.join(args.work, "sparse")
    text = os.path.join(args.work, "text")
    os.makedirs(sparse)
    os.makedirs(text)
    seconds = {}
    seconds["features"] = run(["colmap", "feature_extractor", "--database_path", database, "--image_path", image_folder,
                               "--ImageReader.camera_model", "OPENCV", "--ImageReader.single_camera", "1",
                               "--ImageReader.camera_params", f"{focal},{focal},{k['cx']},{k['cy']},0,0,0,0",
                               "--SiftExtraction.use_gpu", "0", "--SiftExtraction.num_threads", str(args.threads)], log)
    seconds["matching"] = run(["colmap", "sequential_matcher", "--database_path", database,
                               "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads", str(args.threads),
                               "--SequentialMatching.overlap", str(args.overlap)], log)
    seconds["mapping"] = run(["colmap", "mapper", "--database_path", database, "--image_path", image_folder,
                              "--output_path", sparse, "--Mapper.num_threads", str(args.threads)], log)
    models = sorted(os.listdir(sparse))
    if not models:
        sys.exit(f"colmap_poses: the mapper reconstructed nothing; see {log}")
    # The largest model, where the mapper split the dive into several.
    sizes = {}
    for model in models:
        run(["colmap", "model_converter", "--input_path", os.path.join(sparse, model),
             "--output_path", os.path.join(text), "--output_type", "TXT"], log)
        with open(os.path.join(text, "images.txt")) as f:
            lines = [line for line in f if not line.startswith("#")]
        sizes[model] = lines[0::2]
    model = max(sizes, key=lambda m: len(sizes[m]))
    poses = []
    for line in sizes[model]:
        fields = line.split()
        qw, qx, qy, qz, tx, ty, tz = map(float, fields[1:8])
        name = fields[9]
        camera_from_world = quaternion_to_matrix(qw, qx, qy, qz)
        rotation = camera_from_world.T
        position = -rotation @ np.array([tx, ty, tz])
        poses.append((timestamps[name], position, matrix_to_quaternion(rotation)))
    poses.sort(key=lambda pose: pose[0])
    with open(args.out + ".partial", "w") as f:
        f.write("# COLMAP 3.8 (colmap_poses.py): world_from_camera of the left camera, arbitrary unit\n")
        for t, p, q in poses:
            f.write(f"{t:.9f} {p[0]:.9f} {p[1]:.9f} {p[2]:.9f} {q[0]:.9f} {q[1]:.9f} {q[2]:.9f} {q[3]:.9f}\n")
    os.replace(args.out + ".partial", args.out)
    print(json.dumps({"images": len(timestamps), "registered": len(poses), "models": len(models),
                      "starting_focal_px": focal, "seconds": seconds,
                      "total_seconds": sum(seconds.values())}, indent=2))


if __name__ == "__main__":
    main()
