#!/usr/bin/env python3
"""Register an object from a few annotated views, estimate its pose in another frame.

    PYTHONPATH=build/pcl_gaml/python python3 examples/python/estimate.py --out overlay.png
    python3 examples/python/estimate.py --data data/pbr_val --split test --object 7 --views 4

Without --data it generates a small dataset first (pcl_gaml.synth: one new mug, 8 images) in
a temporary folder. The first --views images of the object are the context, the next one is
the target. It prints the estimated and the true pose, the ADD error, and writes an overlay
(green: estimate, red: ground truth) to --out.
"""
import argparse
import sys
import tempfile

import numpy as np

import pcl_gaml


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", help="BOP or Linemod_preprocessed root (default: generate one)")
    parser.add_argument("--split", default="test")
    parser.add_argument("--object", type=int, default=1, help="object id")
    parser.add_argument("--views", type=int, default=4, help="context views")
    parser.add_argument("--model", help="model file (default: the shipped one)")
    parser.add_argument("--threads", type=int, default=2, help="LibTorch threads")
    parser.add_argument("--out", default="overlay.png", help="overlay PNG to write")
    args = parser.parse_args(argv)

    pcl_gaml.set_threads(args.threads)
    with tempfile.TemporaryDirectory() as tmp:
        data = args.data
        if data is None:
            data = tmp + "/data"
            report = pcl_gaml.synth(data, preset="pbr", categories=["mug"], objects_per_category=1,
                                    images_per_object=args.views + 1, split=args.split, seed=7)
            print(f"generated {report['images']} images of {report['objects']} object(s) in {data}")
        dataset = pcl_gaml.open_dataset(data, args.split)
        obj = dataset.load_model(args.object)
        keys = dataset.images_of(args.object)
        if len(keys) < args.views + 1:
            sys.exit(f"object {args.object} is in {len(keys)} images; {args.views + 1} are needed")

        estimator = pcl_gaml.Estimator(pcl_gaml.Model.load(args.model))
        # Views from the dataset; your own would be View(rgb, depth, K, pose, mask) or such tuples.
        views = [dataset.load_view(k, args.object) for k in keys[:args.views]]
        estimator.register(views, obj)

        target = dataset.load_view(keys[args.views], args.object)
        rgb, depth, K = target.rgb, target.depth, target.K  # (H, W, 3) uint8 RGB, float32 metres, 3x3
        result = estimator.estimate(rgb, depth, K)
        np.set_printoptions(precision=4, suppress=True)
        print(f"{obj.name} ({obj.category}) in image {keys[args.views]}: {result}")
        if not result.found:
            print("not found:", result.reason)
            return 1
        print("estimated pose (object to camera, metres):\n", result.pose)
        print("true pose:\n", target.pose)
        error = pcl_gaml.add(obj.sample_points(2000), result.pose, target.pose)
        print(f"ADD {1000 * error:.1f} mm = {error / obj.diameter:.3f} diameters "
              f"({'correct' if error < 0.1 * obj.diameter else 'wrong'} at 0.1 d); "
              f"confidence {result.confidence:.2f}, {result.times['total']:.0f} ms")
        overlay = pcl_gaml.draw_overlay(rgb, K, obj, pose=result.pose, keypoints=result.keypoints,
                                        gt_pose=target.pose)
        pcl_gaml.write_image(args.out, overlay)
        print("overlay ->", args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
