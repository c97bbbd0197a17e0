#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""Open3D's screened Poisson reconstruction, as a user of Open3D would run it:
the peer that `hullmap bench mesh` runs beside hullmap's meshing, in a
process of its own. Reads a PLY cloud (hullmap fuse's, or hullmap points'
whose normals point from each point to its camera), optionally
voxel-downsamples it, removes statistical outliers and estimates normals
(turned towards the cameras), reconstructs with
TriangleMesh.create_from_point_cloud_poisson and trims the vertices whose
density lies below a quantile. Prints a JSON summary.

Example:
  /usr/bin/python3 scripts/peers/open3d_poisson.py --cloud points.ply --out mesh.ply \\
      --voxel-m 0.001 --estimate-normals --depth 10 --trim-quantile 0.05
"""
import argparse
import json
import os
import sys
import time

import numpy as np
import open3d as o3d


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cloud", required=True, help="the PLY cloud with normals")
    parser.add_argument("--out", required=True, help="the mesh to write (PLY; must not exist)")
    parser.add_argument("--voxel-m", type=float, default=0, help="voxel downsampling first (0: none)")
    parser.add_argument("--outlier-neighbours", type=int, default=0,
                        help="statistical outlier removal over this many neighbours, 2 sigma (0: none)")
    parser.add_argument("--estimate-normals", action="store_true",
                        help="estimate normals (24 nearest); the cloud's own normals only turn them")
    parser.add_argument("--depth", type=int, default=10, help="the octree depth of the Poisson solve")
    parser.add_argument("--trim-quantile", type=float, default=0.05,
                        help="vertices with a density below this quantile are removed")
    args = parser.parse_args()
    if os.path.exists(args.out):
        sys.exit(f"{args.out}: exists")
    start = time.monotonic()
    cloud = o3d.io.read_point_cloud(args.cloud)
    if len(cloud.points) == 0 or not cloud.has_normals():
        sys.exit(f"{args.cloud}: no points with normals")
    points_in = len(cloud.points)
    if args.voxel_m > 0:
        cloud = cloud.voxel_down_sample(args.voxel_m)
    if args.outlier_neighbours > 0:
        cloud, _ = cloud.remove_statistical_outlier(nb_neighbors=args.outlier_neighbours, std_ratio=2.0)
    if args.estimate_normals:
        towards_cameras = np.asarray(cloud.normals).copy()
        cloud.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=24))
        normals = np.asarray(cloud.normals)
        normals[np.einsum("ij,ij->i", normals, towards_cameras) < 0] *= -1
        cloud.normals = o3d.utility.Vector3dVector(normals)
    points_meshed = len(cloud.points)
    mesh, densities = o3d.geometry.TriangleMesh.create_from_point_cloud_poisson(cloud, depth=args.depth)
    densities = np.asarray(densities)
    mesh.remove_vertices_by_mask(densities < np.quantile(densities, args.trim_quantile))
    mesh.compute_vertex_normals()
    partial = args.out + ".partial.ply"
    if not o3d.io.write_triangle_mesh(partial, mesh, write_ascii=False):
        sys.exit(f"{args.out}: cannot be written")
    os.replace(partial, args.out)
    print(json.dumps({"mesh": args.out, "points_in": points_in, "points_meshed": points_meshed,
                      "vertices": len(mesh.vertices), "faces": len(mesh.triangles),
                      "seconds": time.monotonic() - start}, indent=2))


if __name__ == "__main__":
    main()
