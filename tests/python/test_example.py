"""examples/python/estimate.py end to end on the session's generated dataset."""
import os
import subprocess
import sys

import pcl_gaml


def test_estimate_example(repo_root, dataset_dir, tmp_path):
    out = tmp_path / "overlay.png"
    script = os.path.join(repo_root, "examples", "python", "estimate.py")
    run = subprocess.run([sys.executable, script, "--data", dataset_dir, "--views", "4", "--threads", "1",
                          "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "estimated pose (object to camera, metres)" in run.stdout
    assert "correct at 0.1 d" in run.stdout, run.stdout  # the shipped model gets this target (seed 7)
    image = pcl_gaml.read_image(out)
    assert image.shape == (240, 240, 3)
