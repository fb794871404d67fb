"""Swing-height coupling study: how far does changing x move the final point of a walking controller?

For a sample of random walking genomes, compares the final pose at x = 0 with x in {0.1, 0.2, 0.4}
for the thesis coupling (swing 1 - x, stance x) and the swing-only variant (stance stays at 0).
Layer 2 assumes x leaves the walk unchanged; the smaller the shift the truer its predictions.
Usage: python swing_height.py [n_controllers] [figure.png]  (the figure: final points at x = 0
and at x = 0.4 for each coupling, joined by the shift)
"""

import sys

import numpy as np

from qdframe_hexapod.tasks import HexapodWalkTask


def final_poses(genomes, swing_height, coupling):
    task = HexapodWalkTask(swing_height=swing_height, coupling=coupling)
    ev = task.evaluate(genomes)
    task.close()
    return np.c_[ev.descriptors, ev.extras["yaw"]], ev.valid


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 40
    genomes = np.random.default_rng(3).random((n, 12))
    ref, ref_valid = final_poses(genomes, 0.0, "swing_only")
    travel = np.hypot(ref[:, 0], ref[:, 1])
    print(f"{n} random controllers, mean travel at x = 0: {travel[ref_valid].mean():.3f} m")
    print("coupling    x    mean_shift_m  max_shift_m  shift/travel  mean_|dyaw|_rad  invalid")
    shifted = {}
    for coupling in ("thesis", "swing_only"):
        for x in (0.1, 0.2, 0.4):
            poses, valid = final_poses(genomes, x, coupling)
            shifted[coupling] = (poses, valid)
            both = valid & ref_valid
            shift = np.hypot(*(poses[both, :2] - ref[both, :2]).T)
            dyaw = np.abs(np.angle(np.exp(1j * (poses[both, 2] - ref[both, 2]))))
            print(f"{coupling:10s}  {x:.1f}  {shift.mean():12.4f}  {shift.max():11.4f}  "
                  f"{shift.mean() / travel[both].mean():12.3f}  {dyaw.mean():15.4f}  {np.sum(~valid):7d}")
    if len(sys.argv) > 2:
        figure(ref, ref_valid, shifted, sys.argv[2])


def figure(ref, ref_valid, shifted, path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4.2), sharex=True, sharey=True)
    for ax, (coupling, (poses, valid)) in zip(axes, shifted.items()):
        both = valid & ref_valid
        ax.scatter(ref[both, 0], ref[both, 1], s=14, c="tab:blue", label="x = 0")
        ax.scatter(poses[both, 0], poses[both, 1], s=14, c="tab:red", label="x = 0.4")
        for a, b in zip(ref[both], poses[both]):
            ax.plot([a[0], b[0]], [a[1], b[1]], c="0.5", lw=0.8)
        shift = np.hypot(*(poses[both, :2] - ref[both, :2]).T)
        ax.set_title(f"{coupling}: mean shift {100 * shift.mean():.1f} cm")
        ax.set_xlabel("final x (m)")
        ax.set_aspect("equal")
    axes[0].set_ylabel("final y (m)")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"figure: {path}")


if __name__ == "__main__":
    main()
